// DistinctPoses: a growing list of sample poses in which no pose is a near-duplicate (sample_poses.h
// near_duplicate) of an earlier one, with a spatial index so that adding a pose does not compare it with
// every kept one (a 10-minute take gives tens of thousands of candidate poses).
//
// The result is exactly that of the pairwise test (a pose is kept iff near_duplicate(kept, pose) is false
// for every kept pose): the index only proposes candidates, near_duplicate decides.
//
// How: every pose has features, each bounded by the thresholds whenever two poses are near-duplicates:
// the 9 entries of each joint's rotation matrix (sign-free: q and -q give the same matrix; two rotations
// with |qa . qb| > cos(r / 2) differ by at most 4 sqrt(1 - cos(r / 2)) in every entry), each component of
// each joint's translation (< translation) and scale (< scale), and each morph weight (< weight). A hash
// grid over a few features (cells twice the bound wide, chosen from the kept poses so that they separate
// them best, re-chosen as the list grows 4x) holds the kept poses; a query visits at most 2^d cells.
// Poses the grid cannot place (other joint or weight count than the first kept pose, a non-finite value, a
// zero-length rotation, a feature beyond 1e12 cells) are compared with every pose, and every query pose
// of that kind is compared with every kept pose, so such poses give the pairwise result too.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/rig/pose.h"
#include "core/rig/sample_poses.h"

namespace tangible {

class DistinctPoses {
 public:
  explicit DistinctPoses(const DuplicateThresholds& thresholds);

  // true when some kept pose is a near-duplicate of `pose` (near_duplicate(kept, pose, thresholds)).
  bool has_near_duplicate(const Pose& pose) const;
  // Keeps `sample` unless has_near_duplicate(sample.pose); returns whether it was kept.
  bool add(SamplePose sample);

  const std::vector<SamplePose>& poses() const { return kept_; }
  // Moves the kept poses out (in the order they were kept); the list is empty afterwards.
  std::vector<SamplePose> take();

  // Diagnostics for tests and benchmarks: the features the grid uses now, and the near_duplicate calls
  // made so far by has_near_duplicate / add.
  int grid_dimensions() const { return static_cast<int>(dims_.size()); }
  long long comparisons() const { return comparisons_; }

 private:
  // Feature k of a pose with J joints: k < 15 J: joint k / 15, entry k % 15 (0-8 rotation matrix row-major,
  // 9-11 translation, 12-14 scale); k >= 15 J: weight k - 15 J.
  double feature(const Pose& pose, int k) const;
  double bound(int k) const;  // half-width of feature k's near-duplicate range (with rounding slack)
  bool regular(const Pose& pose) const;  // of the grid's shape, finite, every rotation normalisable
  // The cell of `pose` along each grid dimension; false when a feature is beyond the grid's range.
  bool cell_of(const Pose& pose, std::vector<int64_t>& cell) const;
  // has_near_duplicate with regular(pose) already known.
  bool near_duplicate_kept(const Pose& pose, bool regular_pose) const;
  void insert_in_grid(int index, bool regular_pose);
  void rebuild();
  void choose_dimensions();

  DuplicateThresholds thresholds_;
  double rotation_bound_, translation_bound_, scale_bound_, weight_bound_;  // +inf: not usable
  std::vector<SamplePose> kept_;
  bool shape_set_ = false;
  size_t joints_ = 0, weights_ = 0;  // the shape of the first kept pose
  std::vector<int> dims_;            // grid features
  std::vector<double> inverse_cell_;  // per grid dimension: 1 / cell width
  std::unordered_map<uint64_t, std::vector<int>> grid_;  // hashed cell -> kept indices
  std::vector<int> outside_;                             // kept indices not in the grid
  size_t in_grid_ = 0;
  size_t next_rebuild_ = 32;
  mutable long long comparisons_ = 0;
};

}  // namespace tangible
