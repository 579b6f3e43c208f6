// DistinctPoses: exactly the pairwise near-duplicate result (a pose is kept iff no earlier kept pose is its
// near-duplicate), through the grid; invalid and edge cases first, then random long streams.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <catch2/catch.hpp>

#include "core/rig/clip_sampling.h"
#include "core/rig/distinct_poses.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/sample_poses.h"
#include "random_draws.h"

using namespace tangible;

namespace {

// The definition: compare every candidate with every kept pose (sample_poses before the grid).
std::vector<int> pairwise_kept_indices(const std::vector<Pose>& poses, const DuplicateThresholds& th) {
  std::vector<int> kept;
  for (size_t i = 0; i < poses.size(); ++i) {
    bool duplicate = false;
    for (int k : kept)
      if (near_duplicate(poses[k], poses[i], th)) {
        duplicate = true;
        break;
      }
    if (!duplicate) kept.push_back(static_cast<int>(i));
  }
  return kept;
}

// The same through DistinctPoses (the index of each kept pose goes in SamplePose::clip).
std::vector<int> distinct_kept_indices(const std::vector<Pose>& poses, const DuplicateThresholds& th,
                                       long long* comparisons = nullptr, int* dimensions = nullptr) {
  DistinctPoses set(th);
  for (size_t i = 0; i < poses.size(); ++i) {
    SamplePose s;
    s.clip = static_cast<int>(i);
    s.pose = poses[i];
    const bool duplicate = set.has_near_duplicate(s.pose);
    CHECK(set.add(s) == !duplicate);
  }
  if (comparisons) *comparisons = set.comparisons();
  if (dimensions) *dimensions = set.grid_dimensions();
  std::vector<int> kept;
  for (const SamplePose& s : set.take()) kept.push_back(s.clip);
  CHECK(set.poses().empty());
  return kept;
}

Pose distinct_test_pose(int joints, int weights) {
  Pose p;
  p.local.resize(joints);
  p.weights.assign(weights, 0.0f);
  return p;
}

// A random walk of poses: each step turns, moves and scales a few joints by about `step` thresholds, and
// now and then jumps back to an earlier pose (so later poses fall near kept ones from long ago).
std::vector<Pose> distinct_random_walk(std::mt19937& rng, int count, int joints, int weights,
                                       const DuplicateThresholds& th, double step) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_int_distribution<int> joint(0, joints - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Pose> out;
  Pose p = distinct_test_pose(joints, weights);
  for (int i = 0; i < count; ++i) {
    if (!out.empty() && u(rng) < 0.05) {  // back to an earlier pose exactly: a duplicate however far the walk went
      p = out[std::uniform_int_distribution<size_t>(0, out.size() - 1)(rng)];
      out.push_back(p);
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      Trs& t = p.local[joint(rng)];
      const Eigen::Vector3d w = test::draw_vector3(n, rng) * step * th.rotation;
      t.rotation = (t.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
      if (u(rng) < 0.5) t.rotation.coeffs() = -t.rotation.coeffs();  // the sign must not matter
      if (u(rng) < 0.3) t.translation += test::draw_vector3(n, rng) * step * th.translation;
      if (u(rng) < 0.1) t.scale += test::draw_vector3(n, rng) * step * th.scale;
    }
    for (float& w : p.weights)
      if (u(rng) < 0.2) w += static_cast<float>(n(rng) * step * th.weight);
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST_CASE("DistinctPoses: an empty list has no duplicates, and take empties it", "[sample_poses]") {
  DistinctPoses set{DuplicateThresholds{}};
  CHECK_FALSE(set.has_near_duplicate(distinct_test_pose(3, 0)));
  CHECK_FALSE(set.has_near_duplicate(Pose{}));
  CHECK(set.take().empty());
  CHECK(set.add(SamplePose{}));      // a pose of no joints and no weights
  CHECK_FALSE(set.add(SamplePose{}));  // ... is a duplicate of itself
  CHECK(set.take().size() == 1);
  CHECK(set.add(SamplePose{}));  // empty again after take
}

TEST_CASE("DistinctPoses: poses of other sizes, non-finite values and zero rotations give the pairwise result",
          "[sample_poses]") {
  const DuplicateThresholds th;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<Pose> poses;
  for (int i = 0; i < 200; ++i) {  // enough poses for the grid to be rebuilt twice
    Pose p = distinct_test_pose(2, 1);
    p.local[0].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * (i % 150), Eigen::Vector3d::UnitX()));
    p.local[1].translation.x() = 0.002 * (i % 70);
    poses.push_back(p);
  }
  Pose odd = distinct_test_pose(3, 1);  // another joint count
  poses.insert(poses.begin() + 3, odd);
  poses.insert(poses.begin() + 150, odd);
  Pose no_weights = distinct_test_pose(2, 0);  // another weight count
  poses.insert(poses.begin() + 5, no_weights);
  poses.push_back(no_weights);
  Pose nan_rotation = poses[10];  // NaN never rejects a rotation in near_duplicate: duplicate of many
  nan_rotation.local[0].rotation.coeffs().setConstant(nan);
  poses.insert(poses.begin() + 20, nan_rotation);
  poses.push_back(poses[40]);
  poses.back().local[0].rotation.coeffs().setConstant(nan);
  Pose zero_rotation = poses[12];  // a zero quaternion is never within the threshold
  zero_rotation.local[1].rotation.coeffs().setZero();
  poses.insert(poses.begin() + 30, zero_rotation);
  poses.push_back(zero_rotation);
  Pose inf_translation = poses[14];  // inf - inf = NaN: never rejects in near_duplicate
  inf_translation.local[1].translation.x() = inf;
  poses.insert(poses.begin() + 60, inf_translation);
  poses.push_back(inf_translation);
  Pose nan_weight = poses[16];  // a NaN weight always rejects
  nan_weight.weights[0] = std::numeric_limits<float>::quiet_NaN();
  poses.insert(poses.begin() + 70, nan_weight);
  poses.push_back(nan_weight);
  Pose far = poses[18];  // beyond the grid's range
  far.local[1].translation.y() = 1e200;
  poses.insert(poses.begin() + 80, far);
  poses.push_back(far);
  const std::vector<int> expected = pairwise_kept_indices(poses, th);
  CHECK(expected.size() < poses.size());  // there are duplicates to drop
  CHECK(distinct_kept_indices(poses, th) == expected);
}

TEST_CASE("DistinctPoses: degenerate thresholds (zero, negative, NaN, infinite, over pi) give the pairwise result",
          "[sample_poses]") {
  std::mt19937 rng(11);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const DuplicateThresholds base;
  const std::vector<Pose> poses = distinct_random_walk(rng, 400, 4, 2, base, 1.0);
  for (int which = 0; which < 4; ++which)
    for (double value : {0.0, -1e-3, nan, inf, 4.0, 1e-300}) {
      DuplicateThresholds th = base;
      (which == 0 ? th.rotation : which == 1 ? th.translation : which == 2 ? th.scale : th.weight) = value;
      INFO("threshold " << which << " = " << value);
      CHECK(distinct_kept_indices(poses, th) == pairwise_kept_indices(poses, th));
    }
}

TEST_CASE("DistinctPoses: random long streams give the pairwise result with far fewer comparisons",
          "[sample_poses]") {
  std::mt19937 rng(5);
  // max_ratio: the grid's near_duplicate calls over (kept^2 / 2), a lower bound of the pairwise test's. The
  // dense walk (steps of 0.3 thresholds: every pose within a few thresholds of the others) is there for the
  // result only: no index over a few features separates such poses.
  struct Case {
    int count, joints, weights;
    double step, max_ratio;
  };
  for (const Case& c : {Case{3000, 1, 0, 0.7, 0.1}, Case{3000, 12, 0, 1.0, 0.1}, Case{3000, 30, 4, 1.5, 0.1},
                        Case{2000, 5, 3, 0.3, 10.0}, Case{3000, 0, 6, 1.0, 0.25}}) {
    DuplicateThresholds th;
    th.translation = 0.01;
    th.weight = 0.01;
    const std::vector<Pose> poses = distinct_random_walk(rng, c.count, std::max(c.joints, 1), c.weights, th, c.step);
    std::vector<Pose> input = poses;
    if (c.joints == 0)
      for (Pose& p : input) p.local.clear();
    long long comparisons = 0;
    int dimensions = 0;
    const std::vector<int> expected = pairwise_kept_indices(input, th);
    INFO(c.count << " poses of " << c.joints << " joints, " << c.weights << " weights: " << expected.size()
                 << " kept");
    CHECK(expected.size() > 100);
    CHECK(expected.size() < input.size());
    CHECK(distinct_kept_indices(input, th, &comparisons, &dimensions) == expected);
    // The pairwise test makes at least (kept^2) / 2 comparisons for the kept poses alone.
    const double pairwise = 0.5 * double(expected.size()) * double(expected.size());
    CHECK(dimensions >= 1);
    CHECK(double(comparisons) < c.max_ratio * pairwise);
  }
}

TEST_CASE("sample_poses: random long clips give the pairwise result", "[sample_poses]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  Skeleton s;
  const int joints = 8;
  for (int j = 0; j < joints; ++j) {
    s.names.push_back("j" + std::to_string(j));
    s.parents.push_back(j - 1);
    s.gltf_nodes.push_back(j);
    Trs t;
    t.translation = Eigen::Vector3d(0, 0.1, 0);
    s.bind_local.push_back(t);
    s.default_local.push_back(t);
    s.root_parent_world.push_back(Eigen::Matrix4d::Identity());
    s.deforming.push_back(1);
  }
  DuplicateThresholds th;
  th.rotation = 2.0 * std::numbers::pi / 180.0;
  std::vector<Clip> clips(3);
  for (size_t c = 0; c < clips.size(); ++c) {
    const int keys = 1500 + 500 * static_cast<int>(c);
    for (int j = 0; j < joints; j += 1 + static_cast<int>(c)) {
      Track rot;
      rot.joint = j;
      rot.path = TrackPath::kRotation;
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      for (int k = 0; k < keys; ++k) {
        // A random walk that holds still now and then (duplicates) and crosses its own path.
        if (k % 40 >= 30) {
        } else {
          const Eigen::Vector3d w = test::draw_vector3(n, rng) * th.rotation;
          q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
        }
        rot.times.push_back(k / 30.0);
        rot.values.push_back(Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
      }
      clips[c].tracks.push_back(rot);
    }
    Track move;
    move.joint = 0;
    move.path = TrackPath::kTranslation;
    for (int k = 0; k < keys; k += 2) {
      move.times.push_back(k / 30.0);
      move.values.push_back(Eigen::Vector4d(0.0005 * (k % 20), 0, 0, 0));
    }
    clips[c].tracks.push_back(move);
    clips[c].key_times = clips[c].tracks[0].times;
    clips[c].duration = clips[c].key_times.back();
  }
  // The reference: every candidate pose against every kept one.
  std::vector<Pose> candidates;
  std::vector<std::pair<int, double>> where;
  const Pose base = default_pose(s);
  for (size_t c = 0; c < clips.size(); ++c)
    for (double t : clips[c].key_times) {
      Pose p;
      sample_clip(clips[c], t, base, p);
      candidates.push_back(p);
      where.push_back({static_cast<int>(c), t});
    }
  const std::vector<int> expected = pairwise_kept_indices(candidates, th);
  int dropped = -1;
  const std::vector<SamplePose> samples = sample_poses(s, clips, th, &dropped);
  REQUIRE(samples.size() == expected.size());
  CHECK(dropped == static_cast<int>(candidates.size() - expected.size()));
  CHECK(dropped > 100);
  for (size_t i = 0; i < samples.size(); ++i) {
    CHECK(samples[i].clip == where[expected[i]].first);
    CHECK(samples[i].time == where[expected[i]].second);
  }
}
