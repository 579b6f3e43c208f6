#include "core/reduction/splitter_candidates.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace tangible {

int SplitterCandidate::covered() const {
  int n = 0;
  for (int o : outlet_of_branch) n += o >= 0;
  return n;
}

std::vector<BranchingNode> find_branching_nodes(const Skeleton& sk, const BoneFrames& frames,
                                                const std::vector<uint8_t>& driven, int device_root) {
  const int n = sk.joint_count();
  const auto children = sk.children();
  std::vector<uint8_t> has(n, 0), in_tree(n, 0);
  for (int j = n - 1; j >= 0; --j) {
    if (driven[j] && sk.parents[j] >= 0) has[j] = 1;
    if (has[j] && sk.parents[j] >= 0) has[sk.parents[j]] = 1;
  }
  for (int j = 0; j < n; ++j) in_tree[j] = j == device_root || (sk.parents[j] >= 0 && in_tree[sk.parents[j]]);
  std::vector<BranchingNode> nodes;
  std::vector<int> node_of(n, -1);
  for (int j = 0; j < n; ++j) {
    if (!in_tree[j]) continue;
    int count = 0;
    for (int c : children[j]) count += has[c];
    if (count < 2) continue;
    BranchingNode b;
    b.joint = j;
    for (int c : children[j])
      if (has[c]) b.branches.push_back(c);
    node_of[j] = static_cast<int>(nodes.size());
    nodes.push_back(b);
  }
  for (BranchingNode& b : nodes) {
    // Enclosing node and branch.
    for (int prev = b.joint, x = sk.parents[b.joint]; x >= 0; prev = x, x = sk.parents[x]) {
      if (node_of[x] < 0) continue;
      b.parent = node_of[x];
      const auto& pb = nodes[b.parent].branches;
      b.parent_branch = static_cast<int>(std::find(pb.begin(), pb.end(), prev) - pb.begin());
      break;
    }
    // Driven bones per branch, stopping below the next branching node.
    for (int c : b.branches) {
      std::vector<int> out, stack{c};
      while (!stack.empty()) {
        const int x = stack.back();
        stack.pop_back();
        if (driven[x]) out.push_back(x);
        if (node_of[x] >= 0) continue;
        for (int y : children[x]) stack.push_back(y);
      }
      std::sort(out.begin(), out.end());
      b.branch_joints.push_back(out);
    }
    // Inlet: the nearest driven bone at or above the node, else the device root's frame.
    for (int x = b.joint; x >= 0; x = sk.parents[x])
      if (driven[x] && sk.parents[x] >= 0) {
        b.inlet_joint = x;
        break;
      }
    b.inlet_frame = b.inlet_joint >= 0 ? frames.part_frame(b.inlet_joint) : frames.world[device_root];
    b.free_orientation = b.inlet_joint < 0 || b.inlet_joint == b.joint;
    if (b.inlet_joint == b.joint) {
      const Eigen::Vector3d in = frames.position[b.joint] - frames.position[sk.parents[b.joint]];
      if (in.norm() > 1e-6 * (1.0 + frames.position[b.joint].norm()))
        b.incoming = (b.inlet_frame.conjugate() * in).normalized();
    }
    for (int c : b.branches) {
      Eigen::Vector3d d = frames.position[c] - frames.position[b.joint];
      if (d.norm() < 1e-6 * (1.0 + frames.position[b.joint].norm())) d = frames.direction[c];
      b.directions.push_back((b.inlet_frame.conjugate() * d).normalized());
    }
  }
  return nodes;
}

namespace {

// Best twist about +x taking the outlet directions d onto the branch directions g (pairs given).
void twist_kabsch(const std::vector<Eigen::Vector3d>& d, const std::vector<Eigen::Vector3d>& g,
                  Eigen::Quaterniond* q, double* max_angle, double* mean_angle) {
  double c = 0.0, s = 0.0;
  for (size_t i = 0; i < d.size(); ++i) {
    c += d[i].y() * g[i].y() + d[i].z() * g[i].z();
    s += d[i].y() * g[i].z() - d[i].z() * g[i].y();
  }
  const double theta = (std::abs(c) + std::abs(s) > 1e-15) ? std::atan2(s, c) : 0.0;
  *q = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()));
  *max_angle = 0.0;
  *mean_angle = 0.0;
  for (size_t i = 0; i < d.size(); ++i) {
    const double a = std::acos(std::clamp((*q * d[i]).dot(g[i]), -1.0, 1.0));
    *max_angle = std::max(*max_angle, a);
    *mean_angle += a / static_cast<double>(d.size());
  }
}

// Best rotation taking the outlet directions d onto the branch directions g, plus the inlet axis +x onto
// `incoming` (weight 1) when that is non-zero: weighted Kabsch (SVD, proper rotation).
void free_kabsch(const std::vector<Eigen::Vector3d>& d, const std::vector<Eigen::Vector3d>& g,
                 const Eigen::Vector3d& incoming, Eigen::Quaterniond* q, double* max_angle,
                 double* mean_angle) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < d.size(); ++i) m += g[i] * d[i].transpose();
  if (incoming.squaredNorm() > 0.5) m += incoming * Eigen::Vector3d::UnitX().transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) s(2, 2) = -1.0;
  *q = Eigen::Quaterniond(Eigen::Matrix3d(svd.matrixU() * s * svd.matrixV().transpose())).normalized();
  *max_angle = 0.0;
  *mean_angle = 0.0;
  for (size_t i = 0; i < d.size(); ++i) {
    const double a = std::acos(std::clamp((*q * d[i]).dot(g[i]), -1.0, 1.0));
    *max_angle = std::max(*max_angle, a);
    *mean_angle += a / static_cast<double>(d.size());
  }
}

}  // namespace

std::vector<SplitterCandidate> splitter_candidates(const std::vector<BranchingNode>& nodes, const Kit& kit,
                                                   double max_angle) {
  std::vector<SplitterCandidate> out;
  for (int ni = 0; ni < static_cast<int>(nodes.size()); ++ni) {
    const BranchingNode& node = nodes[ni];
    const int nb = static_cast<int>(node.branches.size());
    for (int t = 0; t < static_cast<int>(kit.splitters.size()); ++t) {
      const SplitterType& type = kit.splitters[t];
      const int no = static_cast<int>(type.outlet_directions.size());
      if (type.count <= 0 || no < 2) continue;
      std::map<unsigned, SplitterCandidate> best;  // covered-branch mask -> best geometry
      std::vector<int> assign(nb, -1);
      std::vector<uint8_t> used(no, 0);
      // Depth-first over branches: each branch takes a free outlet or none.
      std::vector<Eigen::Vector3d> d, g;
      auto consider = [&]() {
        d.clear();
        g.clear();
        unsigned mask = 0;
        for (int b = 0; b < nb; ++b)
          if (assign[b] >= 0) {
            d.push_back(type.outlet_directions[assign[b]].normalized());
            g.push_back(node.directions[b]);
            mask |= 1u << b;
          }
        if (d.size() < 2) return;
        SplitterCandidate c;
        c.node = ni;
        c.type = t;
        c.outlet_of_branch = assign;
        if (node.free_orientation)
          free_kabsch(d, g, node.incoming, &c.orientation, &c.max_angle, &c.mean_angle);
        else
          twist_kabsch(d, g, &c.orientation, &c.max_angle, &c.mean_angle);
        if (c.max_angle > max_angle) return;
        auto it = best.find(mask);
        if (it == best.end() || c.mean_angle < it->second.mean_angle - 1e-12) best[mask] = c;
      };
      std::function<void(int)> rec = [&](int b) {
        if (b == nb) {
          consider();
          return;
        }
        assign[b] = -1;
        rec(b + 1);
        for (int o = 0; o < no; ++o) {
          if (used[o]) continue;
          used[o] = 1;
          assign[b] = o;
          rec(b + 1);
          used[o] = 0;
          assign[b] = -1;
        }
      };
      if (nb <= 12) rec(0);
      for (auto& [mask, c] : best) out.push_back(c);
    }
    for (int b = 0; b < nb; ++b) {  // phantoms
      SplitterCandidate c;
      c.node = ni;
      c.type = -1;
      c.outlet_of_branch.assign(nb, -1);
      c.outlet_of_branch[b] = 0;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace tangible
