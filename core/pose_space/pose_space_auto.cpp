#include "core/pose_space/pose_space_auto.h"

namespace tangible {

Status PoseSpaceAuto::build(const PoseSpaceSamples& samples) {
  choice_ = PoseSpaceChoice{};
  Result<PoseSpaceChoice> c = choose_pose_space(samples, options_);
  if (!c) return Error{c.error()};
  choice_ = std::move(*c);
  return {};
}

}  // namespace tangible
