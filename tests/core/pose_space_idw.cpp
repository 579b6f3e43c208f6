#include "core/pose_space_idw.h"

#include "core/pose_space_samples.h"
#include "core/retarget.h"
#include "pose_space_fixture.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::make_pose_space_fixture;

TEST_CASE("idw pose space rejects a bad neighbour count", "[pose_space_idw]") {
  const auto f = make_pose_space_fixture(12, 3, 6);
  const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
  REQUIRE(r.ok());
  const Result<PoseSpaceSamples> s = pose_space_samples(f.plan, *r, f.rig.skeleton, f.rig.samples);
  REQUIRE(s.ok());
  CHECK_FALSE(PoseSpaceIdw(0).build(*s).ok());
  CHECK(PoseSpaceIdw(1).build(*s).ok());
}

TEST_CASE("idw pose space: non-negative weights on at most k samples", "[pose_space_idw]") {
  const auto f = make_pose_space_fixture(20, 4, 30, 13);
  const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
  const Result<PoseSpaceSamples> s = pose_space_samples(f.plan, *r, f.rig.skeleton, f.rig.samples);
  REQUIRE(s.ok());
  for (int k : {1, 4, 6, 40}) {
    PoseSpaceIdw p(k);
    REQUIRE(p.build(*s).ok());
    std::vector<Eigen::Quaterniond> out(20);
    for (int i = 0; i < 10; ++i) {
      std::vector<Eigen::Quaterniond> key;
      for (int d : f.driven) key.push_back(f.rotation(d, {std::sin(i), std::cos(2.0 * i)}));
      p.query(key, out);
      int used = 0;
      double sum = 0;
      for (double w : p.last_weights()) {
        CHECK(w >= 0.0);
        used += w > 0;
        sum += w;
      }
      CHECK(used <= std::min(k, 30));
      CHECK(sum == Approx(1.0));
    }
  }
}
