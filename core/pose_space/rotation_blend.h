// RotationBlend: the runtime table shared by the weight-based interpolators. It holds, for every joint
// that is not controlled, the samples' local rotations sign-aligned to a common reference (so blends are
// continuous), and blends them with per-sample weights by normalised quaternion averaging.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "core/pose_space/pose_space_samples.h"

namespace tangible {

struct RotationBlend {
  int joint_count = 0;          // #J
  std::vector<int> controlled;  // #C
  std::vector<int> filled;      // #U joints interpolation fills (PoseSpaceSamples::fill), ascending
  std::vector<int> fixed;       // joints neither controlled nor filled: they keep their rest rotation
  std::vector<Eigen::Quaterniond> rest;  // #J
  // 4 x (#U * #S): column u * #S + s is the aligned (x, y, z, w) of joint filled[u] in sample s.
  Eigen::Matrix<double, 4, Eigen::Dynamic> values;
  int sample_count = 0;  // #S
};

// Errors: validate(samples).
Result<RotationBlend> make_rotation_blend(const PoseSpaceSamples& samples);

// The reference a set of samples' rotations of one joint is sign-aligned to before they are blended: each
// aligned to the first of the set, then their normalised mean (a reference inside the cluster; the first
// itself where that mean vanishes). q: 4 x #S unit quaternions (x, y, z, w), one column per sample;
// column `skip` (if >= 0) is not in the set. Returns a unit vector; (0, 0, 0, 1) for an empty set. The
// one alignment of make_rotation_blend and of the choice's held-out predictions (pose_space_choice.h),
// which must compute the same rotations as the interpolators they stand for.
Eigen::Vector4d rotation_blend_reference(const Eigen::Ref<const Eigen::Matrix4Xd>& q, int skip = -1);

// Copies `controlled` into their joints, the rest rotations into the fixed joints, and blends the filled
// joints with `weights` (#S, any sign). With no samples, or weights summing to a zero quaternion, a joint
// keeps its rest rotation.
void blend_rotations(const RotationBlend& blend, std::span<const double> weights,
                     std::span<const Eigen::Quaterniond> controlled, std::span<Eigen::Quaterniond> local_out);

// The same with only a few non-zero weights: `samples` #K sample indices, `weights` #K.
void blend_rotations_sparse(const RotationBlend& blend, std::span<const int> samples,
                            std::span<const double> weights, std::span<const Eigen::Quaterniond> controlled,
                            std::span<Eigen::Quaterniond> local_out);

// Sign-invariant squared distance between two stacked rotation vectors: sum over entries of
// 1 - (a . b)^2 = sin^2(half angle) (smooth, 0 only for equal rotations; exactly 0 for b = +-a, accurate
// for small angles). a, b: #C unit quaternions each.
double rotation_distance2(std::span<const Eigen::Quaterniond> a, std::span<const Eigen::Quaterniond> b);

}  // namespace tangible
