// PoseSpaceIdw: tapered inverse-distance weighting over the k nearest samples in the full controlled-
// rotation space (modified Shepard). With R the distance to the (k+1)-th nearest sample,
//     w_i = ((R - d_i)_+ / (R d_i))^2,  normalised to sum 1,
// which is continuous (a sample's weight reaches 0 exactly when it leaves the k nearest), reproduces
// each sample at its own key, and never extrapolates (weights are >= 0). Distances as in rotation_blend.h.
#pragma once

#include <vector>

#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/rotation_blend.h"

namespace tangible {

class PoseSpaceIdw final : public PoseInterpolator {
 public:
  explicit PoseSpaceIdw(int neighbours = 6) : neighbours_(neighbours) {}
  std::string_view name() const override { return "idw"; }
  // Errors: validate(samples); neighbours < 1.
  Status build(const PoseSpaceSamples& samples) override;
  void query(std::span<const Eigen::Quaterniond> controlled,
             std::span<Eigen::Quaterniond> local_out) const override;
  std::span<const double> last_weights() const override { return weights_; }

 private:
  int neighbours_;
  RotationBlend blend_;
  int controlled_count_ = 0;
  std::vector<Eigen::Quaterniond> keys_;                     // #S * #C, sample-major
  mutable std::vector<double> distance_, sorted_, weights_;  // #S scratch
};

}  // namespace tangible
