#include "core/reduction/pose_error.h"

#include <cmath>
#include <limits>

namespace tangible {
namespace {

// Unit vector along a joint's bone in its own local frame: towards the mean of its children, or for a
// leaf along the segment from its parent. Bind pose.
Eigen::Vector3d bone_direction_local(const Skeleton& sk, const std::vector<std::vector<int>>& children, int j) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int c : children[j]) d += sk.bind_local[c].translation.normalized();
  if (d.norm() < 1e-9) {
    const Trs& b = sk.bind_local[j];
    const Eigen::Matrix3d rs = b.rotation.toRotationMatrix() * b.scale.asDiagonal();
    if (std::abs(rs.determinant()) > 1e-12) d = rs.inverse() * b.translation;
  }
  if (d.norm() < 1e-9) d = Eigen::Vector3d::UnitX();
  return d.normalized();
}

}  // namespace

std::vector<Eigen::Quaterniond> local_rotations_of(const Pose& pose) {
  std::vector<Eigen::Quaterniond> q(pose.local.size());
  for (size_t i = 0; i < q.size(); ++i) q[i] = pose.local[i].rotation;
  return q;
}

std::vector<Eigen::Quaterniond> bind_rotations(const Skeleton& skeleton) {
  std::vector<Eigen::Quaterniond> q(skeleton.bind_local.size());
  for (size_t i = 0; i < q.size(); ++i) q[i] = skeleton.bind_local[i].rotation;
  return q;
}

ErrorModel make_error_model(const Skeleton& sk, const std::vector<double>& node_weights,
                            const ErrorModelOptions& options) {
  const int n = sk.joint_count();
  ErrorModel m;
  m.diagonal = bind_diagonal(sk);
  if (!(m.diagonal > 0.0)) m.diagonal = 1.0;  // a single joint: any unit will do
  m.marker_weight = options.marker_weight;
  m.attach_satellites = options.attach_satellites;
  m.deforming = sk.deforming;
  m.weight.assign(n, 0.0);
  double total = 0.0;
  for (int j = 0; j < n; ++j) total += j < static_cast<int>(node_weights.size()) ? node_weights[j] : 0.0;
  for (int j = 0; j < n; ++j)
    m.weight[j] = total > 0.0 && j < static_cast<int>(node_weights.size()) ? node_weights[j] / total : 0.0;

  Matrix4dVector bind_world;
  forward_kinematics(sk, bind_pose(sk), bind_world);
  const std::vector<std::vector<int>> children = sk.children();

  // Markers: two points perpendicular to the bone, at marker_length * D in the bind pose.
  m.markers.resize(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d d = bone_direction_local(sk, children, j);
    Eigen::Vector3d a = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u1 = d.cross(a).normalized();
    const Eigen::Vector3d u2 = d.cross(u1).normalized();
    const Eigen::Matrix3d lin = bind_world[j].block<3, 3>(0, 0);
    const Eigen::Vector3d us[2] = {u1, u2};
    for (int k = 0; k < 2; ++k) {
      const double len = (lin * us[k]).norm();
      m.markers[j][k] = us[k] * (options.marker_length * m.diagonal / (len > 1e-12 ? len : 1.0));
    }
  }

  // Device root: the root whose subtree carries the most weight (ties: lowest index).
  std::vector<int> root_of(n);
  std::vector<double> tree_weight(n, 0.0);
  for (int j = 0; j < n; ++j) {
    root_of[j] = sk.parents[j] < 0 ? j : root_of[sk.parents[j]];
    tree_weight[root_of[j]] += m.weight[j] + (sk.deforming[j] ? 1e-9 : 0.0);
  }
  for (int j = 0; j < n; ++j)
    if (sk.parents[j] < 0 && (m.device_root < 0 || tree_weight[j] > tree_weight[m.device_root])) m.device_root = j;

  // Satellite roots follow the nearest joint of the device tree (bind positions).
  m.anchor.assign(n, -1);
  m.anchor_offset.assign(n, Eigen::Matrix4d::Identity());
  for (int r = 0; r < n; ++r) {
    if (sk.parents[r] >= 0 || r == m.device_root || m.device_root < 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (root_of[j] != m.device_root) continue;
      const double dist = (bind_world[j].block<3, 1>(0, 3) - bind_world[r].block<3, 1>(0, 3)).norm();
      if (dist < best) best = dist, m.anchor[r] = j;
    }
    if (m.anchor[r] >= 0) m.anchor_offset[r] = bind_world[m.anchor[r]].inverse() * bind_world[r];
  }
  // Order: joints outside satellite subtrees first (index order), then the satellite subtrees.
  for (int pass = 0; pass < 2; ++pass)
    for (int j = 0; j < n; ++j) {
      const bool satellite = m.anchor[root_of[j]] >= 0;
      if (satellite == (pass == 1)) m.order.push_back(j);
    }
  return m;
}

void device_pose_world(const Skeleton& sk, const ErrorModel& model, const Pose& sample,
                       const std::vector<Eigen::Quaterniond>& local_rotations, bool attach, Matrix4dVector& world) {
  const int n = sk.joint_count();
  world.resize(n);
  for (int j : model.order) {
    const int p = sk.parents[j];
    if (p < 0) {
      if (attach && model.anchor[j] >= 0)
        world[j] = world[model.anchor[j]] * model.anchor_offset[j];
      else
        world[j] = sk.root_parent_world[j] * sample.local[j].matrix();
      continue;
    }
    Trs local = sample.local[j];
    local.rotation = local_rotations[j];
    world[j] = world[p] * local.matrix();
  }
}

double pose_objective(const ErrorModel& model, const Matrix4dVector& device, const Matrix4dVector& sample) {
  double e = 0.0;
  for (size_t j = 0; j < device.size(); ++j) {
    const double w = model.weight[j];
    if (w <= 0.0) continue;
    double s = (device[j].block<3, 1>(0, 3) - sample[j].block<3, 1>(0, 3)).squaredNorm();
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector4d v(model.markers[j][k].x(), model.markers[j][k].y(), model.markers[j][k].z(), 1.0);
      s += model.marker_weight * ((device[j] - sample[j]) * v).head<3>().squaredNorm();
    }
    e += w * s;
  }
  return e / (model.diagonal * model.diagonal);
}

double position_error(const ErrorModel& model, const Matrix4dVector& device, const Matrix4dVector& sample) {
  double sum = 0.0;
  int count = 0;
  for (size_t j = 0; j < device.size(); ++j) {
    if (!model.deforming[j]) continue;
    sum += (device[j].block<3, 1>(0, 3) - sample[j].block<3, 1>(0, 3)).squaredNorm();
    ++count;
  }
  return count ? std::sqrt(sum / count) / model.diagonal : 0.0;
}

}  // namespace tangible
