// PoseSpaceRigid: no interpolation. Every joint that is not controlled keeps its rest rotation: the
// device pose the plan itself measured (the baseline of every comparison).
#pragma once

#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/rotation_blend.h"

namespace tangible {

class PoseSpaceRigid final : public PoseInterpolator {
 public:
  std::string_view name() const override { return "rigid"; }
  // Errors: validate(samples).
  Status build(const PoseSpaceSamples& samples) override;
  void query(std::span<const Eigen::Quaterniond> controlled,
             std::span<Eigen::Quaterniond> local_out) const override;
  std::span<const double> last_weights() const override { return {}; }

 private:
  RotationBlend blend_;  // only its rest rotations and controlled joints are used
};

}  // namespace tangible
