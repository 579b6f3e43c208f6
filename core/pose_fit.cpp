#include "core/pose_fit.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "core/transform.h"

namespace tangible {
namespace {

// A rigid piece of the compressed tree: a driven bone, a root, or an attached satellite root.
struct Segment {
  int parent = -1;            // segment index; -1 for a root placed by the sample
  bool variable = false;      // a driven bone: R is optimised
  Eigen::Matrix3d c_lin;      // offset from the parent's frame to this pre-rotation frame
  Eigen::Vector3d c_t;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // S of the driven bone
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // local rotation (variable segments)
  int var = -1;               // block index of the variable
  int chain_begin = 0, chain_end = 0;  // variable segments at or above this one, in ws.chain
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

struct Workspace {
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

// Normal equations N = sum w B^T B and g = sum w B^T r at the current state (after evaluate()).
void build_normal_equations(Workspace& ws, int nvar) {
  ws.n_mat.setZero(3 * nvar, 3 * nvar);
  ws.g.setZero(3 * nvar);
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
      // d x / d w_b = H_b [w]x u  with u = H_b^-1 (x - p_b): block -H_b [u]x.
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

}  // namespace

SampleTargets make_sample_targets(const Skeleton& sk, const ErrorModel& model, const Pose& sample, bool attach) {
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
      }
      const double e_new = evaluate(ws);
      if (e_new < e) {
        const bool stop = std::abs(e - e_new) <= std::abs(e_new) * options.relative_tolerance +
                                                     options.absolute_tolerance;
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
