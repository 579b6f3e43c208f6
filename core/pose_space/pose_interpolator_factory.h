// pose_interpolator_factory: every pose interpolator by name, and the measured default
// (docs/pose-space.md). The only place that knows all the implementations.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/pose_space/pose_interpolator.h"

namespace tangible {

// A method by name (pose_interpolator_methods(); "rbf-smooth-L" for any L > 0, the linear RBF regularised
// by L times its largest kernel entry); nullptr for an unknown name.
std::unique_ptr<PoseInterpolator> make_pose_interpolator(std::string_view method);
std::vector<std::string> pose_interpolator_methods();
// Whether a method smooths instead of interpolating: its output at a sample's own key differs from the
// value it was given there by a residual it should state ("rbf-smooth-L"). The other methods that blend
// samples reproduce them to rounding; "rigid" blends nothing; "auto" is whatever it chose
// (PoseSpaceChoice::smoothing).
bool pose_interpolator_smooths(std::string_view method);
// What a built interpolator fills with, for people: its name, and for "auto" the configuration it chose
// and that choice's leave-one-out error, e.g. "auto: rbf-gaussian:per-joint (leave-one-out error 0.35% of
// the bind diagonal)".
std::string describe_pose_interpolator(const PoseInterpolator& interpolator);

// The same for a novice: what the bones without a joint part do, in plain words, and the method for a
// tooltip. `interpolator` null (or "rigid"): they keep their rest pose. `other_bones`: how many bones no
// joint part drives (#J - Retarget::bones.size()). E.g. text "The other 102 bones follow your sample poses
// (typical error 0.35% of the character's size).", method "auto: rbf-gaussian:per-joint (leave-one-out
// error 0.35% of the bind diagonal)".
struct FillWords {
  std::string text;
  std::string method;
};
FillWords plain_fill_words(const PoseInterpolator* interpolator, int other_bones);

// The default: "auto", the configuration chosen per character by leave-one-out (pose_space_choice.h,
// docs/pose-space.md).
std::string_view default_pose_interpolator();

}  // namespace tangible
