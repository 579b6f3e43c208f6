#include "core/pose_space/pose_space_idw.h"

#include "pose_space_helpers.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::fixture_key;
using tangible::test::fixture_samples;
using tangible::test::make_pose_space_fixture;

TEST_CASE("idw pose space rejects a bad neighbour count", "[pose_space_idw]") {
  const PoseSpaceSamples s = fixture_samples(make_pose_space_fixture(12, 3, 6));
  CHECK_FALSE(PoseSpaceIdw(0).build(s).ok());
  CHECK(PoseSpaceIdw(1).build(s).ok());
}

TEST_CASE("idw pose space: non-negative weights on at most k samples", "[pose_space_idw]") {
  const auto f = make_pose_space_fixture(20, 4, 30, 13);
  const PoseSpaceSamples s = fixture_samples(f);
  for (int k : {1, 4, 6, 40}) {
    PoseSpaceIdw p(k);
    REQUIRE(p.build(s).ok());
    std::vector<Eigen::Quaterniond> out(20);
    for (int i = 0; i < 10; ++i) {
      p.query(fixture_key(f, {std::sin(i), std::cos(2.0 * i)}), out);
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
