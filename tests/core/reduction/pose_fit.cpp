#include "core/reduction/pose_fit.h"

#include "core/reduction/node_weights.h"
#include "core/rig/transform.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {
ErrorModel model_of(const Rig& rig) { return make_error_model(rig.skeleton, node_weights(rig.skeleton, rig.mesh)); }
}  // namespace

TEST_CASE("pose_fit: no driven bones leaves the bind rotations and reports the rigid error", "[pose_fit]") {
  const Rig rig = test::make_chain_rig(5, 1, 3);
  const ErrorModel m = model_of(rig);
  const SampleTargets t = make_sample_targets(rig.skeleton, m, rig.samples[0].pose, true);
  std::vector<Eigen::Quaterniond> q;
  const PoseFitResult r = fit_pose(rig.skeleton, m, t, std::vector<uint8_t>(5, 0), {}, &q);
  for (int j = 0; j < 5; ++j) CHECK(quat_angle(q[j], rig.skeleton.bind_local[j].rotation) < 1e-12);
  CHECK(r.objective > 0.0);
  CHECK(r.objective == r.initial_objective);
  // Same number from the reference forward kinematics.
  Matrix4dVector dev, ref;
  device_pose_world(rig.skeleton, m, rig.samples[0].pose, q, true, dev);
  device_pose_world(rig.skeleton, m, rig.samples[0].pose, local_rotations_of(rig.samples[0].pose), true, ref);
  CHECK(pose_objective(m, dev, ref) == Approx(r.objective).epsilon(1e-10));
}

TEST_CASE("pose_fit: Gauss-Newton reaches the sample exactly when every bone has a joint", "[pose_fit]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Rig rig = test::make_branching_rig(1, seed);
    const Skeleton& sk = rig.skeleton;
    const ErrorModel m = model_of(rig);
    const SampleTargets t = make_sample_targets(sk, m, rig.samples[0].pose, true);
    std::vector<uint8_t> all(sk.joint_count(), 1);
    // Start far from the answer (the sample itself would be exact from the first step).
    std::mt19937 rng(seed);
    std::vector<Eigen::Quaterniond> init = local_rotations_of(rig.samples[0].pose);
    for (auto& q : init) q = (q * test::random_rotation(rng, 0.7)).normalized();
    std::vector<Eigen::Quaterniond> q;
    const PoseFitResult r = fit_pose(sk, m, t, all, {}, &q, &init);
    INFO("seed " << seed << " iterations " << r.iterations << " start " << r.initial_objective);
    CHECK(r.initial_objective > 1e-3);
    CHECK(r.objective < 1e-14);
    CHECK(r.converged);
    for (int j = 1; j < sk.joint_count(); ++j) CHECK(quat_angle(q[j], rig.samples[0].pose.local[j].rotation) < 1e-5);
  }
}

TEST_CASE("pose_fit: the objective agrees with the reference FK and never rises above the start", "[pose_fit]") {
  const Rig rig = test::make_branching_rig(6, 11);
  const Skeleton& sk = rig.skeleton;
  const ErrorModel m = model_of(rig);
  std::vector<uint8_t> driven(sk.joint_count(), 0);
  driven[1] = driven[4] = driven[8] = 1;
  for (const SamplePose& sp : rig.samples) {
    const SampleTargets t = make_sample_targets(sk, m, sp.pose, true);
    std::vector<Eigen::Quaterniond> q;
    const PoseFitResult r = fit_pose(sk, m, t, driven, {}, &q);
    CHECK(r.objective <= r.initial_objective);
    const PoseFitResult rigid = fit_pose(sk, m, t, std::vector<uint8_t>(sk.joint_count(), 0));
    CHECK(r.objective <= rigid.objective);
    Matrix4dVector dev, ref;
    device_pose_world(sk, m, sp.pose, q, true, dev);
    device_pose_world(sk, m, sp.pose, local_rotations_of(sp.pose), true, ref);
    CHECK(pose_objective(m, dev, ref) == Approx(r.objective).epsilon(1e-9).margin(1e-15));
    for (int j = 0; j < sk.joint_count(); ++j)
      if (!driven[j]) CHECK(quat_angle(q[j], sk.bind_local[j].rotation) < 1e-12);
  }
}

TEST_CASE("pose_fit: converges to a stationary point under non-uniform scale", "[pose_fit]") {
  Rig rig = test::make_chain_rig(4, 1, 5);
  rig.samples[0].pose.local[1].scale = Eigen::Vector3d(1.0, 1.5, 0.7);
  rig.samples[0].pose.local[2].scale = Eigen::Vector3d(1.2, 0.8, 1.1);
  const Skeleton& sk = rig.skeleton;
  const ErrorModel m = model_of(rig);
  const SampleTargets t = make_sample_targets(sk, m, rig.samples[0].pose, true);
  std::vector<uint8_t> driven = {0, 1, 1, 0};
  // From a perturbed start, GN must converge to a stationary point: any small rotation of a driven
  // bone raises the objective (checks the Jacobian indirectly but completely).
  std::vector<Eigen::Quaterniond> q;
  const PoseFitResult r = fit_pose(sk, m, t, driven, {}, &q);
  REQUIRE(r.converged);
  Matrix4dVector dev, ref;
  device_pose_world(sk, m, rig.samples[0].pose, local_rotations_of(rig.samples[0].pose), true, ref);
  for (int j : {1, 2})
    for (int axis = 0; axis < 3; ++axis)
      for (double h : {-1e-3, 1e-3}) {
        std::vector<Eigen::Quaterniond> qq = q;
        Eigen::Vector3d w = Eigen::Vector3d::Zero();
        w[axis] = h;
        qq[j] = (qq[j] * Eigen::Quaterniond(rotation_exp(w))).normalized();
        device_pose_world(sk, m, rig.samples[0].pose, qq, true, dev);
        CHECK(pose_objective(m, dev, ref) >= r.objective - 1e-14);
      }
}

TEST_CASE("pose_fit: the moment form of the normal equations equals the per-point form", "[pose_fit]") {
  const Rig rig = test::make_branching_rig(4, 21);
  const Skeleton& sk = rig.skeleton;
  const ErrorModel m = model_of(rig);
  std::vector<uint8_t> driven(sk.joint_count(), 0);
  driven[1] = driven[2] = driven[5] = driven[8] = driven[9] = 1;
  PoseFitOptions general;
  general.general_jacobian = true;
  for (const SamplePose& sp : rig.samples) {
    const SampleTargets t = make_sample_targets(sk, m, sp.pose, true);
    std::vector<Eigen::Quaterniond> qa, qb;
    const PoseFitResult a = fit_pose(sk, m, t, driven, {}, &qa);
    const PoseFitResult b = fit_pose(sk, m, t, driven, general, &qb);
    CHECK(a.iterations == b.iterations);
    CHECK(a.objective == Approx(b.objective).epsilon(1e-9));
    for (int j = 0; j < sk.joint_count(); ++j) CHECK(quat_angle(qa[j], qb[j]) < 1e-7);
  }
}
