// PoseSpaceRbf: radial basis function interpolation in pose space (Lewis et al. 2000, pose space
// deformation), the alternative to the paper's 2D Delaunay. The distance between two device poses is
// the sign-invariant rotation distance over all controlled joints (rotation_blend.h:
// r^2 = sum_c sin^2(angle_c / 2)), so no information is thrown away by a projection. The RBF system with
// a constant term,
//     [Phi + lambda I  1] [W]   [I]
//     [1^T             0] [c] = [0],
// gives cardinal weights w(x) = W^T k(x) + c: w_i(x_j) = delta_ij up to the tiny regulariser lambda, and
// sum_i w_i(x) = 1 everywhere (partition of unity). They blend the samples' rotations of every joint
// that is not controlled. Samples whose keys (nearly) coincide are merged into one centre (#D <= #S
// centres) that shares its weight equally among them, so repeated device poses neither make the system
// singular nor ill-conditioned. Build is O(#S^3) once; a query is O(#D #C + #S #D + 4 #S #U).
#pragma once

#include <vector>

#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/rotation_blend.h"

namespace tangible {

enum class RbfKernel {
  kLinear,    // phi(r) = r (polyharmonic, conditionally positive definite of order 1: needs the constant)
  kCubic,     // phi(r) = r^3
  kGaussian,  // phi(r) = exp(-(r / width)^2), width = width_scale * mean nearest-neighbour distance
};

struct RbfOptions {
  RbfKernel kernel = RbfKernel::kLinear;
  double width_scale = 2.0;    // Gaussian only
  double regulariser = 1e-12;  // lambda, relative to the largest |Phi| entry (>= 0)
};

class PoseSpaceRbf final : public PoseInterpolator {
 public:
  explicit PoseSpaceRbf(RbfOptions options = {}, std::string name = "rbf")
      : options_(options), name_(std::move(name)) {}
  std::string_view name() const override { return name_; }
  // Errors: validate(samples); a negative regulariser or width; a singular system (with lambda = 0 the
  // linear and Gaussian systems over distinct centres are not singular; the cubic one with only a
  // constant term can be).
  Status build(const PoseSpaceSamples& samples) override;
  void query(std::span<const Eigen::Quaterniond> controlled,
             std::span<Eigen::Quaterniond> local_out) const override;
  std::span<const double> last_weights() const override { return weights_; }

 private:
  double kernel(double r) const;

  // Keys closer than this (r = sqrt(sum_c sin^2(angle_c / 2)), i.e. about 2e-6 rad in all) are one
  // centre: far below what a device resolves, far above rounding.
  static constexpr double kMergeDistance = 1e-6;

  RbfOptions options_;
  std::string name_;
  RotationBlend blend_;
  int controlled_count_ = 0;              // #C
  std::vector<Eigen::Quaterniond> keys_;  // #D * #C distinct centres, centre-major
  double width_ = 1.0;
  Eigen::MatrixXd weights_of_kernel_;    // #S x #D  (W^T, each row divided by its centre's sample count)
  Eigen::VectorXd weights_constant_;     // #S       (c, likewise)
  mutable Eigen::VectorXd k_;            // #D scratch
  mutable std::vector<double> weights_;  // #S, last query
};

}  // namespace tangible
