#include "core/pose_space/pose_interpolator_factory.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/pose_space/pose_space_auto.h"
#include "core/pose_space/pose_space_delaunay.h"
#include "core/pose_space/pose_space_idw.h"
#include "core/pose_space/pose_space_rbf.h"
#include "core/pose_space/pose_space_rigid.h"

namespace tangible {

std::unique_ptr<PoseInterpolator> make_pose_interpolator(std::string_view method) {
  if (method == "rigid") return std::make_unique<PoseSpaceRigid>();
  if (method == "delaunay") return std::make_unique<PoseSpaceDelaunay>();
  if (method == "rbf") return std::make_unique<PoseSpaceRbf>();
  if (method == "rbf-cubic")
    return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kCubic}, "rbf-cubic");
  if (method == "rbf-gaussian")
    return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kGaussian}, "rbf-gaussian");
  if (method == "idw") return std::make_unique<PoseSpaceIdw>();
  if (method == "auto") return std::make_unique<PoseSpaceAuto>();
  // "rbf-smooth-L": the linear RBF regularised by L times its largest kernel entry (smoothing).
  constexpr std::string_view smooth = "rbf-smooth-";
  if (method.starts_with(smooth) && method.size() > smooth.size()) {
    const std::string number(method.substr(smooth.size()));
    char* end = nullptr;
    const double l = std::strtod(number.c_str(), &end);
    if (end == number.c_str() + number.size() && std::isfinite(l) && l > 0)
      return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kLinear, 2.0, l}, std::string(method));
  }
  return nullptr;
}

bool pose_interpolator_smooths(std::string_view method) {
  return method.starts_with("rbf-smooth-") && make_pose_interpolator(method) != nullptr;
}

std::vector<std::string> pose_interpolator_methods() {
  return {"rigid", "delaunay", "rbf", "rbf-cubic", "rbf-gaussian", "idw", "rbf-smooth-0.01", "auto"};
}

std::string_view default_pose_interpolator() { return "auto"; }

std::string describe_pose_interpolator(const PoseInterpolator& interpolator) {
  std::string out(interpolator.name());
  const auto* chooser = dynamic_cast<const PoseSpaceAuto*>(&interpolator);
  const PoseSpaceChoice* c = chooser ? chooser->choice() : nullptr;
  if (!c) return out;
  if (!c->measured) return out + ": " + c->label + " (too few samples to choose by leave-one-out)";
  char text[96];
  std::snprintf(text, sizeof text, " (leave-one-out error %.2f%% of the bind diagonal)", 100.0 * c->loo_error);
  return out + ": " + c->label + text;
}

FillWords plain_fill_words(const PoseInterpolator* interpolator, int other_bones) {
  FillWords w;
  w.method = interpolator ? describe_pose_interpolator(*interpolator) : std::string("rigid");
  const std::string bones = other_bones == 1 ? "The other bone" : "The other " + std::to_string(other_bones) + " bones";
  if (other_bones <= 0) {
    w.text = "Every bone has a joint part.";
    return w;
  }
  if (!interpolator || interpolator->name() == "rigid") {
    w.text = bones + (other_bones == 1 ? " keeps its" : " keep their") + " rest pose.";
    return w;
  }
  w.text = bones + (other_bones == 1 ? " follows" : " follow") + " your sample poses";
  const auto* chooser = dynamic_cast<const PoseSpaceAuto*>(interpolator);
  const PoseSpaceChoice* c = chooser ? chooser->choice() : nullptr;
  if (c && c->measured) {
    char text[96];
    std::snprintf(text, sizeof text, " (typical error %.2f%% of the character's size)", 100.0 * c->loo_error);
    w.text += text;
  }
  w.text += ".";
  return w;
}

}  // namespace tangible
