// PoseSpaceDelaunay: the paper's pose-space interpolation (§3.2, after Buck et al. 2000). The samples'
// keys (stacked, sign-aligned quaternions of the controlled joints) are reduced by PCA to their two
// largest components and triangulated (Delaunay, core/pose_space/delaunay_2d.h). A query is projected to 2D,
// located, and its barycentric coordinates blend the three samples' rotations of every other joint.
// Outside the hull the nearest point on the hull is used. Degenerate sample sets fall back gracefully:
// collinear points (or 2 samples) interpolate along the line, coincident points (or 1 sample, or no
// controlled joint) average them, no sample gives the rest rotations.
#pragma once

#include <array>
#include <vector>

#include "core/pose_space/delaunay_2d.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/rotation_blend.h"

namespace tangible {

class PoseSpaceDelaunay final : public PoseInterpolator {
 public:
  std::string_view name() const override { return "delaunay"; }
  Status build(const PoseSpaceSamples& samples) override;
  void query(std::span<const Eigen::Quaterniond> controlled,
             std::span<Eigen::Quaterniond> local_out) const override;
  std::span<const double> last_weights() const override { return weights_; }

  // 2D pose-space point of a key (#C rotations), and the samples' points (for tools and tests).
  Eigen::Vector2d project(std::span<const Eigen::Quaterniond> controlled) const;
  const Delaunay2d& triangulation() const { return tri_; }

 private:
  // Fills up to three (sample, weight) pairs for a 2D point; returns how many.
  int locate(const Eigen::Vector2d& p, std::array<int, 3>& samples, std::array<double, 3>& weights) const;

  RotationBlend blend_;
  // PCA: x = stacked aligned keys (4 #C); point = basis * (x - mean).
  std::vector<Eigen::Vector4d> reference_;          // #C sign references
  Eigen::VectorXd mean_;                            // 4 #C
  Eigen::Matrix<double, 2, Eigen::Dynamic> basis_;  // 2 x 4 #C
  Delaunay2d tri_;
  // Runtime triangle data: barycentric (l1, l2) = to_bary[t] * (p - origin[t]), l0 = 1 - l1 - l2.
  std::vector<Eigen::Matrix2d> to_bary_;
  std::vector<Eigen::Vector2d> origin_;
  std::vector<int> distinct_;            // dimension 0: the samples to average
  mutable std::vector<double> weights_;  // #S, last query
};

}  // namespace tangible
