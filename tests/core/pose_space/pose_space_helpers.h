// Set-up shared by the pose-space tests: the interpolator data of a synthetic fixture
// (tests/pose_space_fixture.h) and its device keys at hidden parameters. Catch2 only (REQUIRE), so not
// for the benchmark. Names carry "fixture" so that no other test header defines an inline function of
// the same name with another body (an ODR clash of that kind made these tests depend on -O levels).
#pragma once

#include <catch2/catch.hpp>
#include <vector>

#include "core/pose_space/pose_space_samples.h"
#include "core/device/retarget.h"
#include "pose_space_fixture.h"

namespace tangible::test {

// The fixture's samples as an interpolator gets them (refit + leaves unless `options` say otherwise).
inline PoseSpaceSamples fixture_samples(const PoseSpaceFixture& f,
                                        const PoseSpaceSampleOptions& options = {}) {
  const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
  REQUIRE(r.ok());
  Result<PoseSpaceSamples> s =
      pose_space_samples(f.plan, *r, f.rig.skeleton, f.rig.samples, nullptr, options);
  REQUIRE(s.ok());
  return *s;
}

// The device key (#C rotations of the driven joints, in f.driven order) at hidden parameters ab.
inline std::vector<Eigen::Quaterniond> fixture_key(const PoseSpaceFixture& f, const Eigen::Vector2d& ab) {
  std::vector<Eigen::Quaterniond> k;
  for (int d : f.driven) k.push_back(f.rotation(d, ab));
  return k;
}

}  // namespace tangible::test
