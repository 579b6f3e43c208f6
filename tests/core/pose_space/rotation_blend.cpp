// The runtime table of the weight-based interpolators (core/pose_space/rotation_blend.h), tested directly.
#include "core/pose_space/rotation_blend.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "axis_rotation.h"
#include "core/rig/transform.h"
#include "test_support.h"

using namespace tangible;

namespace {

using test::about_z;

// 4 joints: 0 root (fixed by the fill flags), 1 controlled, 2 and 3 filled. Two samples.
PoseSpaceSamples blend_samples() {
  PoseSpaceSamples s;
  s.joint_count = 4;
  s.controlled = {1};
  s.rest = {about_z(0.1), about_z(0.2), about_z(0.3), about_z(0.4)};
  s.fill = {0, 0, 1, 1};
  s.keys = {{about_z(0.0)}, {about_z(1.0)}};
  // Joint 3's second value is given with the opposite sign: the same rotation.
  s.values = {{about_z(0), about_z(0), about_z(0.0), about_z(0.5)},
              {about_z(0), about_z(0), about_z(0.8), Eigen::Quaterniond(-about_z(0.9).coeffs())}};
  return s;
}

}  // namespace

TEST_CASE("rotation_blend rejects invalid samples", "[rotation_blend]") {
  PoseSpaceSamples s = blend_samples();
  s.values[1].pop_back();
  CHECK_FALSE(make_rotation_blend(s).ok());
  s = blend_samples();
  s.fill.pop_back();
  CHECK_FALSE(make_rotation_blend(s).ok());
}

TEST_CASE("rotation_blend sorts joints and aligns the signs of the samples", "[rotation_blend]") {
  const Result<RotationBlend> b = make_rotation_blend(blend_samples());
  REQUIRE(b.ok());
  CHECK(b->joint_count == 4);
  CHECK(b->sample_count == 2);
  CHECK(b->controlled == std::vector<int>{1});
  CHECK(b->filled == std::vector<int>{2, 3});
  CHECK(b->fixed == std::vector<int>{0});
  REQUIRE(b->values.cols() == 4);
  // Joint 3's two columns are in the same hemisphere after alignment.
  CHECK(b->values.col(2).dot(b->values.col(3)) > 0);
  // An empty fill list fills every joint that is not controlled.
  PoseSpaceSamples all = blend_samples();
  all.fill.clear();
  const Result<RotationBlend> ba = make_rotation_blend(all);
  REQUIRE(ba.ok());
  CHECK(ba->filled == std::vector<int>{0, 2, 3});
  CHECK(ba->fixed.empty());
}

TEST_CASE("blend_rotations: weights, the controlled and the fixed joints", "[rotation_blend]") {
  const Result<RotationBlend> b = make_rotation_blend(blend_samples());
  REQUIRE(b.ok());
  const std::vector<Eigen::Quaterniond> controlled{about_z(0.7)};
  std::vector<Eigen::Quaterniond> out(4);
  const std::vector<double> first{1.0, 0.0}, half{0.5, 0.5};
  blend_rotations(*b, first, controlled, out);
  CHECK(out[1].coeffs() == controlled[0].coeffs());  // bit for bit
  CHECK(quat_angle(out[0], about_z(0.1)) < 1e-15);   // fixed: rest
  CHECK(quat_angle(out[2], about_z(0.0)) < 1e-12);
  CHECK(quat_angle(out[3], about_z(0.5)) < 1e-12);
  // Equal weights of two rotations about one axis: the middle angle (normalised quaternion average),
  // also for the sample given with the opposite sign.
  blend_rotations(*b, half, controlled, out);
  CHECK(quat_angle(out[2], about_z(0.4)) < 1e-12);
  CHECK(quat_angle(out[3], about_z(0.7)) < 1e-12);
  // Weights that cancel: the joint keeps its rest rotation.
  const std::vector<double> cancel{1.0, -1.0};
  PoseSpaceSamples same = blend_samples();
  same.values[1] = same.values[0];
  const Result<RotationBlend> bs = make_rotation_blend(same);
  REQUIRE(bs.ok());
  blend_rotations(*bs, cancel, controlled, out);
  CHECK(quat_angle(out[2], about_z(0.3)) < 1e-15);
  CHECK(quat_angle(out[3], about_z(0.4)) < 1e-15);
}

TEST_CASE("blend_rotations_sparse equals the dense blend", "[rotation_blend]") {
  const Result<RotationBlend> b = make_rotation_blend(blend_samples());
  REQUIRE(b.ok());
  const std::vector<Eigen::Quaterniond> controlled{about_z(0.2)};
  std::vector<Eigen::Quaterniond> dense(4), sparse(4);
  blend_rotations(*b, std::vector<double>{0.25, 0.75}, controlled, dense);
  const std::vector<int> which{1, 0};
  blend_rotations_sparse(*b, which, std::vector<double>{0.75, 0.25}, controlled, sparse);
  for (int j = 0; j < 4; ++j) CHECK(quat_angle(dense[j], sparse[j]) < 1e-14);
  // No samples at all: every filled joint keeps its rest rotation.
  PoseSpaceSamples none = blend_samples();
  none.keys.clear();
  none.values.clear();
  const Result<RotationBlend> b0 = make_rotation_blend(none);
  REQUIRE(b0.ok());
  blend_rotations(*b0, std::vector<double>{}, controlled, dense);
  CHECK(quat_angle(dense[2], about_z(0.3)) < 1e-15);
  CHECK(quat_angle(dense[3], about_z(0.4)) < 1e-15);
}

TEST_CASE("rotation_distance2 is sin^2 of the half angle, sign-invariant", "[rotation_blend]") {
  const std::vector<Eigen::Quaterniond> a{about_z(0.3), about_z(-1.0)};
  const std::vector<Eigen::Quaterniond> b{about_z(0.3 + 0.5), Eigen::Quaterniond(-about_z(-1.0).coeffs())};
  CHECK(rotation_distance2(a, a) == 0.0);
  CHECK(rotation_distance2(a, b) == Approx(std::pow(std::sin(0.25), 2)).epsilon(1e-12));
  CHECK(rotation_distance2(a, b) == rotation_distance2(b, a));
  // Small angles keep their relative precision (no 1 - c^2 cancellation).
  const std::vector<Eigen::Quaterniond> c{about_z(0.3 + 2e-9), about_z(-1.0)};
  CHECK(rotation_distance2(a, c) == Approx(1e-18).epsilon(1e-6));
  // Half a turn apart: the largest distance, 1 per joint.
  const std::vector<Eigen::Quaterniond> d{about_z(0.3 + std::numbers::pi), about_z(-1.0 + std::numbers::pi)};
  CHECK(rotation_distance2(a, d) == Approx(2.0).epsilon(1e-12));
}
