// pose_interpolator_factory: every pose interpolator by name, and the measured default
// (docs/pose-space.md). The only place that knows all the implementations.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/pose_space/pose_interpolator.h"

namespace tangible {

// A method by name (pose_interpolator_methods()); nullptr for an unknown name.
std::unique_ptr<PoseInterpolator> make_pose_interpolator(std::string_view method);
std::vector<std::string> pose_interpolator_methods();
// The method the leave-one-out measurement found best (docs/pose-space.md).
std::string_view default_pose_interpolator();

}  // namespace tangible
