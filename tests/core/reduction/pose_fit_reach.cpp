// core/reduction/pose_fit with restricted joints (PoseFitOptions::reach): the fitted rotations stay
// within the kit joint's end stops, and the fit is no worse than clamping the free fit afterwards.
#include <numbers>

#include "core/device/joint_limits.h"
#include "core/reduction/node_weights.h"
#include "core/reduction/pose_fit.h"
#include "core/rig/transform.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("pose_fit reach: an empty reach list leaves the fit free, limits keep every rotation reachable",
          "[pose_fit]") {
  const Rig rig = test::make_chain_rig(5, 1, 3);
  const Skeleton& sk = rig.skeleton;
  const ErrorModel m = make_error_model(sk, node_weights(sk, rig.mesh));
  const SampleTargets t = make_sample_targets(sk, m, rig.samples[0].pose, true);
  std::vector<uint8_t> driven(5, 1);
  driven[0] = 0;
  std::vector<Eigen::Quaterniond> free_q, empty_q, limited_q;
  const PoseFitResult free_fit = fit_pose(sk, m, t, driven, {}, &free_q);

  JointReach none;
  none.type.has_angle[3] = false;  // restricted type, but no bone listed
  PoseFitOptions o;
  o.reach = &none;
  const PoseFitResult empty_fit = fit_pose(sk, m, t, driven, o, &empty_q);
  CHECK(empty_fit.objective == free_fit.objective);

  // Tight stops (bends +-10 degrees, twist +-5, no twist2), pre = post = identity: q = R.
  JointReach reach;
  reach.type.has_angle = {true, true, true, false};
  const double d = std::numbers::pi / 180.0;
  reach.type.min_angle = {-5 * d, -10 * d, -10 * d, 0.0};
  reach.type.max_angle = {5 * d, 10 * d, 10 * d, 0.0};
  for (int j = 1; j < 5; ++j) {
    reach.bones.push_back(j);
    reach.pre.push_back(Eigen::Quaterniond::Identity());
    reach.post.push_back(Eigen::Quaterniond::Identity());
  }
  o.reach = &reach;
  const PoseFitResult limited = fit_pose(sk, m, t, driven, o, &limited_q);
  INFO("free " << free_fit.objective << " limited " << limited.objective);
  bool free_out_of_reach = false;
  for (int j = 1; j < 5; ++j) {
    const JointAngles a = joint_angles_without_twist2(limited_q[j]);
    CHECK(std::abs(a.twist1) <= 5 * d + 1e-9);
    CHECK(std::abs(a.bend_a) <= 10 * d + 1e-9);
    CHECK(std::abs(a.bend_b) <= 10 * d + 1e-9);
    free_out_of_reach |= reachable_joint_rotation(free_q[j], reach.type).angularDistance(free_q[j]) > 1e-6;
  }
  REQUIRE(free_out_of_reach);  // the stops are active in this pose
  CHECK(limited.objective >= free_fit.objective);
  // Clamping the free fit afterwards is a feasible answer; the projected fit must do at least as well.
  std::vector<Eigen::Quaterniond> clamped = free_q;
  for (int j = 1; j < 5; ++j) clamped[j] = reachable_joint_rotation(free_q[j], reach.type);
  Matrix4dVector dev, ref;
  device_pose_world(sk, m, rig.samples[0].pose, clamped, true, dev);
  device_pose_world(sk, m, rig.samples[0].pose, local_rotations_of(rig.samples[0].pose), true, ref);
  CHECK(limited.objective <= pose_objective(m, dev, ref) * (1.0 + 1e-9));
}
