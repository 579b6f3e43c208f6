// forward_kinematics against a brute-force reference: each joint's world matrix as the product of the
// local matrices along its chain, built by walking up the parents.
#include <cmath>

#include <catch2/catch.hpp>
#include <numbers>

#include "core/rig/forward_kinematics.h"

using namespace tangible;

namespace {

// A small branching rig with a non-identity placement above the root and non-uniform scale in the chain:
// 0 root, 1 spine (child of 0), 2 left (child of 1), 3 right (child of 1), 4 tip (child of 2).
Skeleton small_rig() {
  Skeleton s;
  s.names = {"root", "spine", "left", "right", "tip"};
  s.parents = {-1, 0, 1, 1, 2};
  s.gltf_nodes = {0, 1, 2, 3, 4};
  s.bind_local.resize(5);
  const Eigen::Vector3d t[5] = {{0, 1, 0}, {0, 0.5, 0}, {0.3, 0.2, 0}, {-0.3, 0.2, 0}, {0.4, 0, 0.1}};
  const Eigen::Vector3d axis[5] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 1}, {1, 1, 0}};
  const double angle[5] = {0.3, -0.2, 0.9, -0.9, 0.5};
  for (int j = 0; j < 5; ++j) {
    s.bind_local[j].translation = t[j];
    s.bind_local[j].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(angle[j], axis[j].normalized()));
  }
  s.bind_local[2].scale = Eigen::Vector3d(1.0, 2.0, 0.5);
  s.default_local = s.bind_local;
  s.default_local[2].rotation = Eigen::Quaterniond::Identity();
  Eigen::Matrix4d above = Eigen::Matrix4d::Identity();
  above.block<3, 3>(0, 0) = 100.0 * Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  above.block<3, 1>(0, 3) = Eigen::Vector3d(5, 0, -2);
  s.root_parent_world.assign(5, Eigen::Matrix4d::Identity());
  s.root_parent_world[0] = above;
  s.deforming = {1, 1, 1, 1, 1};
  return s;
}

Eigen::Matrix4d brute_force_world(const Skeleton& s, const Pose& pose, int j) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  int root = j;
  for (int k = j; k >= 0; k = s.parents[k]) {
    m = pose.local[k].matrix() * m;
    root = k;
  }
  return s.root_parent_world[root] * m;
}

}  // namespace

TEST_CASE("forward_kinematics: an empty skeleton gives no matrices", "[forward_kinematics]") {
  Skeleton s;
  Matrix4dVector world(3);
  forward_kinematics(s, Pose{}, world);
  CHECK(world.empty());
  CHECK(bind_diagonal(s) == 0.0);
  CHECK(joint_positions(world).rows() == 0);
}

TEST_CASE("forward_kinematics matches the product along each chain", "[forward_kinematics]") {
  const Skeleton s = small_rig();
  for (const Pose& pose : {bind_pose(s), default_pose(s)}) {
    Matrix4dVector world;
    forward_kinematics(s, pose, world);
    REQUIRE(world.size() == 5);
    for (int j = 0; j < 5; ++j) CHECK((world[j] - brute_force_world(s, pose, j)).cwiseAbs().maxCoeff() < 1e-9);
    const Eigen::MatrixX3d p = joint_positions(world);
    for (int j = 0; j < 5; ++j) CHECK((p.row(j).transpose() - world[j].block<3, 1>(0, 3)).norm() == 0.0);
  }
  // The poses differ only at "left": its children move, the other joints do not.
  Matrix4dVector a, b;
  forward_kinematics(s, bind_pose(s), a);
  forward_kinematics(s, default_pose(s), b);
  CHECK((a[3] - b[3]).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((a[4] - b[4]).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("bind_diagonal is the diagonal of the joints' world bind box", "[forward_kinematics]") {
  const Skeleton s = small_rig();
  Matrix4dVector world;
  forward_kinematics(s, bind_pose(s), world);
  Eigen::Vector3d lo = world[0].block<3, 1>(0, 3), hi = lo;
  for (const auto& w : world) {
    lo = lo.cwiseMin(w.block<3, 1>(0, 3));
    hi = hi.cwiseMax(w.block<3, 1>(0, 3));
  }
  CHECK(std::abs(bind_diagonal(s) - (hi - lo).norm()) < 1e-9);
}
