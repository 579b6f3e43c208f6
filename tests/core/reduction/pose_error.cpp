#include "core/reduction/pose_error.h"

#include <cmath>
#include <numbers>

#include "core/rig/forward_kinematics.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {

// Four joints straight up +y, one unit apart, bind rotations identity: joints at y = 0, 1, 2, 3.
Rig straight_chain() {
  return test::make_test_rig({-1, 0, 1, 2}, {{0, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}}, 1, 1, 0.5, false);
}

Pose with_rotation(const Skeleton& sk, int joint, const Eigen::Quaterniond& q) {
  Pose p = bind_pose(sk);
  p.local[joint].rotation = q;
  return p;
}

Matrix4dVector world_of(const Skeleton& sk, const Pose& pose) {
  Matrix4dVector w;
  forward_kinematics(sk, pose, w);
  return w;
}

}  // namespace

TEST_CASE("pose_error: a pose against itself has no error", "[pose_error]") {
  const Rig rig = test::make_chain_rig(5, 3, 7);  // random bind rotations and samples
  const Skeleton& sk = rig.skeleton;
  const ErrorModel model = make_error_model(sk, std::vector<double>(sk.joint_count(), 1.0));
  for (const SamplePose& s : rig.samples) {
    const Matrix4dVector sample = world_of(sk, s.pose);
    Matrix4dVector device;
    device_pose_world(sk, model, s.pose, local_rotations_of(s.pose), true, device);
    CHECK(pose_objective(model, device, sample) == Approx(0.0).margin(1e-24));
    CHECK(position_error(model, device, sample) == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("pose_error: the model's weights sum to one and the diagonal is the joints' extent",
          "[pose_error]") {
  const Rig rig = straight_chain();
  const ErrorModel model = make_error_model(rig.skeleton, {2.0, 1.0, 1.0, 0.0});
  CHECK(model.diagonal == Approx(3.0));
  REQUIRE(model.weight.size() == 4);
  CHECK(model.weight[0] == Approx(0.5));
  CHECK(model.weight[3] == 0.0);
  CHECK(model.weight[0] + model.weight[1] + model.weight[2] + model.weight[3] == Approx(1.0));
  CHECK(model.device_root == 0);
}

TEST_CASE("pose_error: position error by hand on a bent chain", "[pose_error]") {
  // Joint 1 turned 90 degrees about z moves joint 2 from (0,2,0) to (-1,1,0) and joint 3 from (0,3,0) to
  // (-2,1,0): squared distances 2 and 8 over 4 deforming joints, RMS sqrt(10 / 4), over the diagonal 3.
  const Rig rig = straight_chain();
  const Skeleton& sk = rig.skeleton;
  const ErrorModel model = make_error_model(sk, std::vector<double>(4, 1.0));
  const Pose bent = with_rotation(
      sk, 1, Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())));
  const Matrix4dVector sample = world_of(sk, bent);
  Matrix4dVector device;
  device_pose_world(sk, model, bent, bind_rotations(sk), true, device);  // a device with no joint
  CHECK(position_error(model, device, sample) == Approx(std::sqrt(10.0 / 4.0) / 3.0).epsilon(1e-12));
  CHECK(pose_objective(model, device, sample) > 0.0);
  // With the joint on bone 1 the device reaches the sample exactly.
  std::vector<Eigen::Quaterniond> rotations = bind_rotations(sk);
  rotations[1] = bent.local[1].rotation;
  device_pose_world(sk, model, bent, rotations, true, device);
  CHECK(position_error(model, device, sample) == Approx(0.0).margin(1e-12));
}

TEST_CASE("pose_error: twist is invisible to positions but seen by the markers", "[pose_error]") {
  const Rig rig = straight_chain();
  const Skeleton& sk = rig.skeleton;
  // Joint 2 twisted about its bone (+y): no joint moves, the markers of joints 2 and 3 turn.
  const Pose twisted =
      with_rotation(sk, 2, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY())));
  const Matrix4dVector sample = world_of(sk, twisted);
  ErrorModelOptions with_markers;
  with_markers.marker_weight = 0.5;
  ErrorModelOptions without_markers;
  without_markers.marker_weight = 0.0;
  const ErrorModel seen = make_error_model(sk, std::vector<double>(4, 1.0), with_markers);
  const ErrorModel blind = make_error_model(sk, std::vector<double>(4, 1.0), without_markers);
  Matrix4dVector device;
  device_pose_world(sk, seen, twisted, bind_rotations(sk), true, device);
  CHECK(position_error(seen, device, sample) == Approx(0.0).margin(1e-12));
  CHECK(pose_objective(seen, device, sample) > 1e-4);
  CHECK(pose_objective(blind, device, sample) == Approx(0.0).margin(1e-24));
}

TEST_CASE("pose_error: joints of weight zero are not in the objective, but in the position error",
          "[pose_error]") {
  const Rig rig = straight_chain();
  const Skeleton& sk = rig.skeleton;
  const ErrorModel model = make_error_model(sk, {1.0, 1.0, 0.0, 0.0});
  // Joint 2 turned: only joint 3 moves, which has weight 0.
  const Pose bent =
      with_rotation(sk, 2, Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())));
  const Matrix4dVector sample = world_of(sk, bent);
  Matrix4dVector device;
  device_pose_world(sk, model, bent, bind_rotations(sk), true, device);
  CHECK(position_error(model, device, sample) > 0.01);
  CHECK(pose_objective(model, device, sample) < 1e-3 * position_error(model, device, sample));
}

TEST_CASE("pose_error: the root takes the sample's placement (the device senses local rotations only)",
          "[pose_error]") {
  const Rig rig = straight_chain();
  const Skeleton& sk = rig.skeleton;
  const ErrorModel model = make_error_model(sk, std::vector<double>(4, 1.0));
  Pose moved = bind_pose(sk);
  moved.local[0].translation = Eigen::Vector3d(5, -2, 1);
  moved.local[0].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  const Matrix4dVector sample = world_of(sk, moved);
  Matrix4dVector device;
  device_pose_world(sk, model, moved, bind_rotations(sk), true, device);
  CHECK((device[0] - sample[0]).norm() < 1e-12);
  CHECK(position_error(model, device, sample) == Approx(0.0).margin(1e-12));
}

TEST_CASE("pose_error: local_rotations_of and bind_rotations", "[pose_error]") {
  const Rig rig = test::make_chain_rig(3, 1, 2);
  const Skeleton& sk = rig.skeleton;
  const std::vector<Eigen::Quaterniond> of = local_rotations_of(rig.samples[0].pose);
  const std::vector<Eigen::Quaterniond> bind = bind_rotations(sk);
  REQUIRE(of.size() == 3);
  REQUIRE(bind.size() == 3);
  for (int j = 0; j < 3; ++j) {
    CHECK(of[j].coeffs() == rig.samples[0].pose.local[j].rotation.coeffs());
    CHECK(bind[j].coeffs() == sk.bind_local[j].rotation.coeffs());
  }
}
