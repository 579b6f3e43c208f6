#include "core/pose_space_rbf.h"

#include "core/pose_space_samples.h"
#include "core/retarget.h"
#include "pose_space_fixture.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::make_pose_space_fixture;
using tangible::test::PoseSpaceFixture;

namespace {

PoseSpaceSamples samples_of(const PoseSpaceFixture& f, const PoseSpaceSampleOptions& options = {}) {
  const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
  REQUIRE(r.ok());
  Result<PoseSpaceSamples> s = pose_space_samples(f.plan, *r, f.rig.skeleton, f.rig.samples, nullptr, options);
  REQUIRE(s.ok());
  return *s;
}

}  // namespace

TEST_CASE("rbf pose space rejects bad options", "[pose_space_rbf]") {
  const PoseSpaceSamples s = samples_of(make_pose_space_fixture(12, 3, 6));
  CHECK_FALSE(PoseSpaceRbf({RbfKernel::kLinear, 2.0, -1.0}).build(s).ok());
  CHECK_FALSE(PoseSpaceRbf({RbfKernel::kGaussian, 0.0, 1e-9}).build(s).ok());
  // Repeated keys with no regulariser: singular, said so instead of returning garbage.
  PoseSpaceSamples rep = s;
  rep.keys[1] = rep.keys[0];
  const Status st = PoseSpaceRbf({RbfKernel::kLinear, 2.0, 0.0}).build(rep);
  REQUIRE_FALSE(st.ok());
  CHECK(st.error().find("singular") != std::string::npos);
  // The default regulariser copes: both repeated samples share the weight.
  PoseSpaceRbf p;
  REQUIRE(p.build(rep).ok());
  std::vector<Eigen::Quaterniond> out(12);
  p.query(rep.keys[0], out);
  CHECK(p.last_weights()[0] + p.last_weights()[1] == Approx(1.0).margin(1e-6));
}

TEST_CASE("rbf pose space: every kernel reproduces samples and sums to one", "[pose_space_rbf]") {
  const PoseSpaceFixture f = make_pose_space_fixture(30, 4, 20, 11);
  const PoseSpaceSamples s = samples_of(f);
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
    std::vector<Eigen::Quaterniond> key;
    for (int d : f.driven) key.push_back(f.rotation(d, {0.33, -0.41}));
    p.query(key, out);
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
  const PoseSpaceSamples s = samples_of(f, {PoseSpaceValues::kSample, PoseSpaceFill::kAll});
  REQUIRE(p.build(s).ok());
  double err = 0, rigid = 0;
  int filled = 0;
  std::vector<Eigen::Quaterniond> out(30);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d ab(0.8 * std::sin(1.3 * i), 0.8 * std::cos(0.7 * i));
    std::vector<Eigen::Quaterniond> key;
    for (int d : f.driven) key.push_back(f.rotation(d, ab));
    p.query(key, out);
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
