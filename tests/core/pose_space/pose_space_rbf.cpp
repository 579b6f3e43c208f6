#include "core/pose_space/pose_space_rbf.h"

#include "pose_space_helpers.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::fixture_key;
using tangible::test::fixture_samples;
using tangible::test::make_pose_space_fixture;
using tangible::test::PoseSpaceFixture;

TEST_CASE("rbf pose space rejects bad options", "[pose_space_rbf]") {
  const PoseSpaceSamples s = fixture_samples(make_pose_space_fixture(12, 3, 6));
  CHECK_FALSE(PoseSpaceRbf({RbfKernel::kLinear, 2.0, -1.0}).build(s).ok());
  CHECK_FALSE(PoseSpaceRbf({RbfKernel::kGaussian, 0.0, 1e-9}).build(s).ok());
}

TEST_CASE("rbf pose space: repeated keys are one centre that shares its weight", "[pose_space_rbf]") {
  const PoseSpaceSamples s = fixture_samples(make_pose_space_fixture(12, 3, 6));
  // Sample 1 repeats sample 0's key (with the other sign on one quaternion, the same rotation), sample 3
  // is 1e-9 away from sample 2's. Without merging the system was singular with lambda = 0, and with the
  // default lambda = 1e-12 the weights were amplified by 1 / lambda: their sum at sample 0 was off by up
  // to 1e-4 depending on the data.
  PoseSpaceSamples rep = s;
  rep.keys[1] = rep.keys[0];
  rep.keys[1][0].coeffs() = -rep.keys[1][0].coeffs();
  rep.keys[3] = rep.keys[2];
  rep.keys[3][1] =
      (rep.keys[3][1] * Eigen::Quaterniond(Eigen::AngleAxisd(2e-9, Eigen::Vector3d::UnitX()))).normalized();
  for (double lambda : {0.0, 1e-12}) {
    for (RbfKernel k : {RbfKernel::kLinear, RbfKernel::kCubic, RbfKernel::kGaussian}) {
      INFO("lambda " << lambda << " kernel " << static_cast<int>(k));
      PoseSpaceRbf p({k, 2.0, lambda});
      REQUIRE(p.build(rep).ok());
      std::vector<Eigen::Quaterniond> out(12);
      for (int i = 0; i < rep.sample_count(); ++i) {
        p.query(rep.keys[i], out);
        const int pair = i < 2 ? 0 : i < 4 ? 2 : -1;
        for (int j = 0; j < rep.sample_count(); ++j) {
          const double expected = pair >= 0 ? (j == pair || j == pair + 1 ? 0.5 : 0.0) : (j == i ? 1.0 : 0.0);
          // Sample 3 is queried 1e-9 away from its merged centre, where the weights have slopes of ~1.
          CHECK(p.last_weights()[j] == Approx(expected).margin(i == 3 ? 1e-7 : 1e-9));
        }
      }
    }
  }
}

TEST_CASE("rbf pose space: every kernel reproduces samples and sums to one", "[pose_space_rbf]") {
  const PoseSpaceFixture f = make_pose_space_fixture(30, 4, 20, 11);
  const PoseSpaceSamples s = fixture_samples(f);
  for (RbfKernel k : {RbfKernel::kLinear, RbfKernel::kCubic, RbfKernel::kGaussian}) {
    INFO("kernel " << static_cast<int>(k));
    PoseSpaceRbf p({k, 2.0, 1e-12});
    REQUIRE(p.build(s).ok());
    std::vector<Eigen::Quaterniond> out(30);
    for (int i = 0; i < s.sample_count(); ++i) {
      p.query(s.keys[i], out);
      for (int j = 0; j < s.sample_count(); ++j)
        CHECK(p.last_weights()[j] == Approx(i == j ? 1.0 : 0.0).margin(1e-6));
    }
    // Away from the samples the weights are a partition of unity.
    p.query(fixture_key(f, {0.33, -0.41}), out);
    double sum = 0;
    for (double w : p.last_weights()) sum += w;
    CHECK(sum == Approx(1.0).margin(1e-9));
  }
}

TEST_CASE("rbf pose space interpolates a smooth pose function well", "[pose_space_rbf]") {
  // Held-out points of the fixture's smooth (a, b) -> pose map: the interpolated rotations of the
  // joints that are not driven land much closer to the truth than the rest rotations.
  const PoseSpaceFixture f = make_pose_space_fixture(30, 4, 40, 12);
  // The interpolation itself: true sample rotations on every joint that is not driven.
  PoseSpaceRbf p;
  const PoseSpaceSamples s = fixture_samples(f, {PoseSpaceValues::kSample, PoseSpaceFill::kAll});
  REQUIRE(p.build(s).ok());
  double err = 0, rigid = 0;
  int filled = 0;
  std::vector<Eigen::Quaterniond> out(30);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d ab(0.8 * std::sin(1.3 * i), 0.8 * std::cos(0.7 * i));
    p.query(fixture_key(f, ab), out);
    for (int j = 0; j < 30; ++j) {
      if (!s.fill[j]) continue;
      filled += i == 0;
      err += quat_angle(out[j], f.rotation(j, ab));
      rigid += quat_angle(f.rig.skeleton.bind_local[j].rotation, f.rotation(j, ab));
    }
  }
  INFO("rbf " << err << " rigid " << rigid);
  CHECK(filled >= 5);
  CHECK(err < 0.2 * rigid);
}
