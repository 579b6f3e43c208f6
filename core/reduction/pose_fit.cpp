#include "core/reduction/pose_fit.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/device/joint_limits.h"
#include "core/rig/transform.h"

namespace tangible {
namespace {

// A rigid piece of the compressed tree: a driven bone, a root, or an attached satellite root.
struct Segment {
  int parent = -1;        // segment index; -1 for a root placed by the sample
  bool variable = false;  // a driven bone: R is optimised
  Eigen::Matrix3d c_lin;  // offset from the parent's frame to this pre-rotation frame
  Eigen::Vector3d c_t;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // S of the driven bone
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // local rotation (variable segments)
  int var = -1;                                     // block index of the variable
  int reach = -1;                                   // index into PoseFitOptions::reach->bones, -1: free
  int chain_begin = 0, chain_end = 0;               // variable segments at or above this one, in ws.chain
  // Per evaluation: world position and linear part; H = G R (before S), Hinv its inverse.
  Eigen::Vector3d p;
  Eigen::Matrix3d A, H, Hinv;
};

struct Point {
  int seg = 0;
  Eigen::Vector3d y;       // coordinates in the segment's frame (after its rotation and scale)
  Eigen::Vector3d target;  // world position in the sample pose
  double w = 0.0;          // weight, including 1 / D^2
};

struct Moments {
  double m0 = 0.0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();  // sum w x
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();  // sum w x x^T
  Eigen::Vector3d r = Eigen::Vector3d::Zero();   // sum w r
  Eigen::Vector3d xr = Eigen::Vector3d::Zero();  // sum w x cross r
};

struct Workspace {
  bool force_general = false;  // tests: always take the per-point Jacobian
  std::vector<Moments> moments;
  std::vector<Eigen::Matrix3d> rot;
  std::vector<int> seg_of;
  Matrix4dVector q;  // offset of each joint's frame in its segment's frame
  std::vector<Segment> segs;
  std::vector<Point> pts;
  std::vector<int> chain;
  std::vector<Eigen::Matrix3d> saved_r;
  std::vector<Eigen::Matrix3d> blocks;
  Eigen::MatrixXd n_mat, system;
  Eigen::VectorXd g, delta;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

// The local rotation of a restricted bone moved to the nearest one its joint part reaches.
void project_to_reach(const JointReach& reach, Segment& s) {
  const Eigen::Quaterniond q(s.R);
  const Eigen::Quaterniond part = reach.pre[s.reach].conjugate() * q * reach.post[s.reach].conjugate();
  const Eigen::Quaterniond reached =
      reach.pre[s.reach] * reachable_joint_rotation(part, reach.type) * reach.post[s.reach];
  s.R = reached.normalized().toRotationMatrix();
}

double evaluate(Workspace& ws) {
  for (Segment& s : ws.segs) {
    if (s.parent < 0) continue;  // placed by the sample, constant
    const Segment& p = ws.segs[s.parent];
    const Eigen::Matrix3d g = p.A * s.c_lin;
    s.p = p.p + p.A * s.c_t;
    if (s.variable) {
      s.H = g * s.R;
      s.A = s.H * s.scale.asDiagonal();
    } else {
      s.A = g;
      s.H = g;
    }
  }
  double e = 0.0;
  for (const Point& pt : ws.pts) {
    const Segment& s = ws.segs[pt.seg];
    e += pt.w * (s.p + s.A * pt.y - pt.target).squaredNorm();
  }
  return e;
}

// Normal equations N = sum w B^T B and g = sum w B^T r at the current state (after evaluate()), one
// 3x3 block per pair of driven bones. General form, per point: B_b = -H_b [H_b^-1 (x - p_b)]x.
void build_normal_equations_general(Workspace& ws) {
  for (Segment& s : ws.segs)
    if (s.variable) s.Hinv = s.H.inverse();
  for (const Point& pt : ws.pts) {
    const Segment& s = ws.segs[pt.seg];
    const int len = s.chain_end - s.chain_begin;
    if (len == 0) continue;
    const Eigen::Vector3d x = s.p + s.A * pt.y;
    const Eigen::Vector3d r = x - pt.target;
    for (int a = 0; a < len; ++a) {
      const Segment& b = ws.segs[ws.chain[s.chain_begin + a]];
      const Eigen::Vector3d u = b.Hinv * (x - b.p);
      ws.blocks[a] = -b.H * skew(u);
    }
    for (int a = 0; a < len; ++a) {
      const int va = ws.segs[ws.chain[s.chain_begin + a]].var;
      const Eigen::Matrix3d bt = pt.w * ws.blocks[a].transpose();
      ws.g.segment<3>(3 * va) += bt * r;
      for (int c = 0; c < len; ++c) {
        const int vc = ws.segs[ws.chain[s.chain_begin + c]].var;
        ws.n_mat.block<3, 3>(3 * va, 3 * vc) += bt * ws.blocks[c];
      }
    }
  }
}

// When every driven frame H_b is a rotation times a uniform scale, B_b = -[x - p_b]x Q_b (Q_b the
// rotation of H_b: the Jacobian columns are cross products of world axes with lever arms), and the sums
// over points reduce to moments of each driven bone's subtree: O(points + driven^2) per iteration.
void build_normal_equations_similar(Workspace& ws) {
  const size_t ns = ws.segs.size();
  ws.moments.assign(ns, Moments{});
  for (const Point& pt : ws.pts) {
    const Segment& s = ws.segs[pt.seg];
    if (s.chain_end == s.chain_begin) continue;
    const Eigen::Vector3d x = s.p + s.A * pt.y;
    const Eigen::Vector3d r = x - pt.target;
    Moments& m = ws.moments[pt.seg];
    m.m0 += pt.w;
    m.m1 += pt.w * x;
    m.m2 += pt.w * x * x.transpose();
    m.r += pt.w * r;
    m.xr += pt.w * x.cross(r);
  }
  for (size_t k = ns; k-- > 0;) {  // subtree sums (segments are parents-first)
    const int p = ws.segs[k].parent;
    if (p >= 0) {
      Moments& a = ws.moments[p];
      const Moments& b = ws.moments[k];
      a.m0 += b.m0, a.m1 += b.m1, a.m2 += b.m2, a.r += b.r, a.xr += b.xr;
    }
  }
  for (size_t k = 0; k < ns; ++k) {
    Segment& a = ws.segs[k];
    if (!a.variable) continue;
    const Moments& m = ws.moments[k];
    const Eigen::Matrix3d qa = a.H / std::cbrt(a.H.determinant());
    ws.rot[k] = qa;
    ws.g.segment<3>(3 * a.var) = qa.transpose() * (m.xr - a.p.cross(m.r));
    const double tr = m.m2.trace();
    for (int i = a.chain_begin; i < a.chain_end; ++i) {
      const int ci = ws.chain[i];
      const Segment& c = ws.segs[ci];
      // K = sum w ((u . v) I - v u^T), u = x - p_a, v = x - p_c, over the subtree of a.
      const double uv = tr - a.p.dot(m.m1) - c.p.dot(m.m1) + m.m0 * a.p.dot(c.p);
      const Eigen::Matrix3d vu =
          m.m2 - m.m1 * a.p.transpose() - c.p * m.m1.transpose() + m.m0 * c.p * a.p.transpose();
      const Eigen::Matrix3d k_ac = uv * Eigen::Matrix3d::Identity() - vu;
      const Eigen::Matrix3d qc = ci == static_cast<int>(k) ? qa : ws.rot[ci];
      const Eigen::Matrix3d block = qa.transpose() * k_ac * qc;
      ws.n_mat.block<3, 3>(3 * a.var, 3 * c.var) = block;
      if (c.var != a.var) ws.n_mat.block<3, 3>(3 * c.var, 3 * a.var) = block.transpose();
    }
  }
}

bool is_similarity(const Eigen::Matrix3d& h) {
  const Eigen::Matrix3d g = h.transpose() * h;
  const double s2 = g.trace() / 3.0;
  return s2 > 0.0 && (g - s2 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-9 * s2 &&
         h.determinant() > 0.0;
}

void build_normal_equations(Workspace& ws, int nvar) {
  ws.n_mat.setZero(3 * nvar, 3 * nvar);
  ws.g.setZero(3 * nvar);
  ws.rot.resize(ws.segs.size());
  bool similar = !ws.force_general;
  for (const Segment& s : ws.segs)
    if (similar && s.variable && !is_similarity(s.H)) similar = false;
  if (similar)
    build_normal_equations_similar(ws);
  else
    build_normal_equations_general(ws);
}

}  // namespace

SampleTargets make_sample_targets(const Skeleton& sk, const ErrorModel& model, const Pose& sample,
                                  bool attach) {
  SampleTargets t;
  t.pose = &sample;
  t.attach = attach;
  const int n = sk.joint_count();
  device_pose_world(sk, model, sample, local_rotations_of(sample), attach, t.sample_world);
  t.bind_rotated.resize(n);
  t.root_world.assign(n, Eigen::Matrix4d::Identity());
  for (int j = 0; j < n; ++j) {
    Trs local = sample.local[j];
    local.rotation = sk.bind_local[j].rotation;
    t.bind_rotated[j] = local.matrix();
    if (sk.parents[j] < 0) t.root_world[j] = sk.root_parent_world[j] * sample.local[j].matrix();
  }
  return t;
}

PoseFitResult fit_pose(const Skeleton& sk, const ErrorModel& model, const SampleTargets& targets,
                       const std::vector<uint8_t>& driven, const PoseFitOptions& options,
                       std::vector<Eigen::Quaterniond>* local_rotations,
                       const std::vector<Eigen::Quaterniond>* initial) {
  thread_local Workspace ws;
  ws.force_general = options.general_jacobian;
  const int n = sk.joint_count();
  const Pose& pose = *targets.pose;
  ws.seg_of.assign(n, -1);
  ws.q.resize(n);
  ws.segs.clear();
  ws.pts.clear();
  ws.chain.clear();
  int nvar = 0;

  // Compressed tree.
  for (int j : model.order) {
    const int p = sk.parents[j];
    Segment s;
    if (p < 0) {
      if (targets.attach && model.anchor[j] >= 0) {
        const int a = model.anchor[j];
        const Eigen::Matrix4d c = ws.q[a] * model.anchor_offset[j];
        s.parent = ws.seg_of[a];
        s.c_lin = c.block<3, 3>(0, 0);
        s.c_t = c.block<3, 1>(0, 3);
      } else {
        s.p = targets.root_world[j].block<3, 1>(0, 3);
        s.A = targets.root_world[j].block<3, 3>(0, 0);
        s.H = s.A;
      }
    } else if (driven[j]) {
      const Eigen::Matrix4d& qp = ws.q[p];
      s.parent = ws.seg_of[p];
      s.variable = true;
      s.var = nvar++;
      s.c_lin = qp.block<3, 3>(0, 0);
      s.c_t = qp.block<3, 1>(0, 3) + qp.block<3, 3>(0, 0) * pose.local[j].translation;
      s.scale = pose.local[j].scale;
      s.R = (initial ? (*initial)[j] : pose.local[j].rotation).normalized().toRotationMatrix();
      if (options.reach && !options.reach->type.unrestricted()) {
        const std::vector<int>& bones = options.reach->bones;
        const auto it = std::find(bones.begin(), bones.end(), j);
        if (it != bones.end()) {
          s.reach = static_cast<int>(it - bones.begin());
          project_to_reach(*options.reach, s);
        }
      }
    } else {
      ws.seg_of[j] = ws.seg_of[p];
      ws.q[j] = ws.q[p] * targets.bind_rotated[j];
      continue;
    }
    s.chain_begin = static_cast<int>(ws.chain.size());
    if (s.variable) ws.chain.push_back(static_cast<int>(ws.segs.size()));
    if (s.parent >= 0) {
      const Segment& ps = ws.segs[s.parent];
      for (int k = ps.chain_begin; k < ps.chain_end; ++k) ws.chain.push_back(ws.chain[k]);
    }
    s.chain_end = static_cast<int>(ws.chain.size());
    ws.seg_of[j] = static_cast<int>(ws.segs.size());
    ws.q[j].setIdentity();
    ws.segs.push_back(s);
  }

  // Points: each weighted node and its two markers.
  const double inv_d2 = 1.0 / (model.diagonal * model.diagonal);
  for (int j = 0; j < n; ++j) {
    const double w = model.weight[j];
    if (w <= 0.0) continue;
    const Eigen::Matrix4d& q = ws.q[j];
    const Eigen::Matrix4d& tw = targets.sample_world[j];
    ws.pts.push_back({ws.seg_of[j], q.block<3, 1>(0, 3), tw.block<3, 1>(0, 3), w * inv_d2});
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d& v = model.markers[j][k];
      ws.pts.push_back({ws.seg_of[j], q.block<3, 3>(0, 0) * v + q.block<3, 1>(0, 3),
                        tw.block<3, 3>(0, 0) * v + tw.block<3, 1>(0, 3), w * model.marker_weight * inv_d2});
    }
  }

  PoseFitResult result;
  double e = evaluate(ws);
  result.initial_objective = e;
  if (nvar > 0) {
    ws.blocks.resize(nvar);
    ws.saved_r.resize(ws.segs.size());
    double lambda = 0.0;
    bool need_build = true;
    for (int it = 0; it < options.max_iterations; ++it) {
      result.iterations = it + 1;
      if (e <= options.absolute_tolerance) {
        result.converged = true;
        break;
      }
      if (need_build) build_normal_equations(ws, nvar);
      const double max_diag = ws.n_mat.diagonal().maxCoeff();
      if (!(max_diag > 0.0)) {  // nothing moves with these rotations
        result.converged = true;
        break;
      }
      ws.system = ws.n_mat;
      for (int i = 0; i < 3 * nvar; ++i)
        ws.system(i, i) += lambda * std::max(ws.n_mat(i, i), 1e-9 * max_diag) + 1e-12 * max_diag;
      ws.ldlt.compute(ws.system);
      ws.delta = ws.ldlt.solve(-ws.g);
      for (size_t s = 0; s < ws.segs.size(); ++s) {
        Segment& seg = ws.segs[s];
        if (!seg.variable) continue;
        ws.saved_r[s] = seg.R;
        seg.R = seg.R * rotation_exp(ws.delta.segment<3>(3 * seg.var));
        if (seg.reach >= 0) project_to_reach(*options.reach, seg);
      }
      const double e_new = evaluate(ws);
      if (e_new < e) {
        const bool stop =
            std::abs(e - e_new) <= std::abs(e_new) * options.relative_tolerance + options.absolute_tolerance;
        e = e_new;
        lambda = lambda < 1e-6 ? 0.0 : lambda * 0.1;
        need_build = true;
        if (stop) {
          result.converged = true;
          break;
        }
      } else {
        for (size_t s = 0; s < ws.segs.size(); ++s)
          if (ws.segs[s].variable) ws.segs[s].R = ws.saved_r[s];
        evaluate(ws);  // restore positions for the next build
        lambda = lambda == 0.0 ? 1e-4 : lambda * 10.0;
        need_build = false;
        if (lambda > 1e8) {  // no descent direction left: at a minimum within rounding
          result.converged = true;
          break;
        }
      }
    }
  } else {
    result.converged = true;
  }
  result.objective = e;

  if (local_rotations) {
    local_rotations->resize(n);
    for (int j = 0; j < n; ++j) {
      (*local_rotations)[j] = sk.bind_local[j].rotation;
      const int s = ws.seg_of[j];
      if (sk.parents[j] >= 0 && driven[j]) {  // j owns segment s
        Eigen::Quaterniond q(ws.segs[s].R);
        (*local_rotations)[j] = q.normalized();
      }
    }
  }
  return result;
}

}  // namespace tangible
