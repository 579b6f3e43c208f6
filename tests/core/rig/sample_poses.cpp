// sample_poses: one pose per key time, near-duplicates (within the thresholds) dropped across clips.
#include <cmath>

#include <catch2/catch.hpp>
#include <numbers>

#include "core/rig/sample_poses.h"

using namespace tangible;

namespace {

Skeleton one_joint() {
  Skeleton s;
  s.names = {"a"};
  s.parents = {-1};
  s.gltf_nodes = {0};
  s.bind_local.resize(1);
  s.default_local.resize(1);
  s.root_parent_world.assign(1, Eigen::Matrix4d::Identity());
  s.deforming = {1};
  return s;
}

// A clip turning joint 0 about z through the given angles (degrees) at t = 0, 1, 2, ...
Clip turning(const std::vector<double>& degrees) {
  Clip c;
  Track t;
  t.joint = 0;
  t.path = TrackPath::kRotation;
  for (size_t k = 0; k < degrees.size(); ++k) {
    t.times.push_back(double(k));
    const Eigen::Quaterniond q(Eigen::AngleAxisd(degrees[k] * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()));
    t.values.push_back(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
  }
  c.tracks.push_back(t);
  c.key_times = t.times;
  c.duration = t.times.empty() ? 0.0 : t.times.back();
  return c;
}

}  // namespace

TEST_CASE("sample_poses: no clips or keys give no samples", "[sample_poses]") {
  int dropped = -1;
  CHECK(sample_poses(one_joint(), {}, DuplicateThresholds{}, &dropped).empty());
  CHECK(dropped == 0);
  CHECK(sample_poses(one_joint(), {turning({})}, DuplicateThresholds{}, nullptr).empty());
}

TEST_CASE("near_duplicate: poses of different sizes are never duplicates", "[sample_poses]") {
  Pose a, b;
  a.local.resize(1);
  b.local.resize(2);
  CHECK_FALSE(near_duplicate(a, b, DuplicateThresholds{}));
  b.local.resize(1);
  CHECK(near_duplicate(a, b, DuplicateThresholds{}));
}

TEST_CASE("sample_poses: rotations within the threshold are dropped, beyond it kept", "[sample_poses]") {
  DuplicateThresholds th;  // 0.5 degrees
  int dropped = 0;
  // 0, 0.3 (dup of 0), 1.0, 1.4 (dup of 1.0), 0.2 (dup of 0), -179.9 vs 180 sign: 180 and -179.9 are 0.1 apart
  auto samples = sample_poses(one_joint(), {turning({0.0, 0.3, 1.0, 1.4, 0.2, 180.0, -179.9})}, th, &dropped);
  CHECK(dropped == 4);
  REQUIRE(samples.size() == 3);
  CHECK(samples[0].time == 0.0);
  CHECK(samples[1].time == 2.0);
  CHECK(samples[2].time == 5.0);
  // Across clips: the second clip's pose equals one of the first clip's.
  samples = sample_poses(one_joint(), {turning({0.0, 10.0}), turning({10.0, 20.0})}, th, &dropped);
  CHECK(dropped == 1);
  REQUIRE(samples.size() == 3);
  CHECK(samples[2].clip == 1);
  CHECK(samples[2].time == 1.0);
}

TEST_CASE("near_duplicate: translation and scale thresholds", "[sample_poses]") {
  DuplicateThresholds th;
  th.translation = 0.01;
  th.scale = 0.001;
  Pose a, b;
  a.local.resize(2);
  b.local.resize(2);
  b.local[1].translation = Eigen::Vector3d(0.009, 0, 0);
  CHECK(near_duplicate(a, b, th));
  b.local[1].translation = Eigen::Vector3d(0.011, 0, 0);
  CHECK_FALSE(near_duplicate(a, b, th));
  b.local[1].translation.setZero();
  b.local[0].scale = Eigen::Vector3d(1.002, 1, 1);
  CHECK_FALSE(near_duplicate(a, b, th));
}
