#include "core/pose_space/pose_interpolator.h"

#include <string>

#include "core/pose_space/pose_space_delaunay.h"
#include "core/pose_space/pose_space_idw.h"
#include "core/pose_space/pose_space_rbf.h"
#include "core/pose_space/rotation_blend.h"
#include "core/rig/transform.h"

namespace tangible {
namespace {

// No interpolation: every joint that is not controlled keeps its rest rotation.
class RigidInterpolator final : public PoseInterpolator {
 public:
  std::string_view name() const override { return "rigid"; }
  Status build(const PoseSpaceSamples& samples) override {
    Result<RotationBlend> b = make_rotation_blend(samples);
    if (!b) return Error{b.error()};
    blend_ = std::move(*b);
    return {};
  }
  void query(std::span<const Eigen::Quaterniond> controlled,
             std::span<Eigen::Quaterniond> out) const override {
    for (int j = 0; j < blend_.joint_count; ++j) out[j] = blend_.rest[j];
    for (size_t k = 0; k < blend_.controlled.size(); ++k) out[blend_.controlled[k]] = controlled[k];
  }
  std::span<const double> last_weights() const override { return {}; }

 private:
  RotationBlend blend_;
};

}  // namespace

Status validate(const PoseSpaceSamples& s) {
  const std::string what = "pose-space samples";
  if (s.joint_count < 0) return Error{what + ": negative joint count"};
  if (static_cast<int>(s.rest.size()) != s.joint_count)
    return Error{what + ": " + std::to_string(s.rest.size()) + " rest rotations for " +
                 std::to_string(s.joint_count) + " joints"};
  for (int j = 0; j < s.joint_count; ++j)
    if (!usable_rotation(s.rest[j]))
      return Error{what + ": rest rotation of joint " + std::to_string(j) + " is not a rotation"};
  std::vector<uint8_t> seen(s.joint_count, 0);
  for (size_t k = 0; k < s.controlled.size(); ++k) {
    const int c = s.controlled[k];
    if (c < 0 || c >= s.joint_count)
      return Error{what + ": controlled joint " + std::to_string(k) + " is " + std::to_string(c) +
                   ", outside 0.." + std::to_string(s.joint_count - 1)};
    if (seen[c]) return Error{what + ": joint " + std::to_string(c) + " is controlled twice"};
    seen[c] = 1;
  }
  if (!s.fill.empty() && static_cast<int>(s.fill.size()) != s.joint_count)
    return Error{what + ": " + std::to_string(s.fill.size()) + " fill flags for " +
                 std::to_string(s.joint_count) + " joints"};
  if (s.values.size() != s.keys.size())
    return Error{what + ": " + std::to_string(s.keys.size()) + " keys but " +
                 std::to_string(s.values.size()) + " values"};
  for (size_t i = 0; i < s.keys.size(); ++i) {
    const std::string where = what + ": sample " + std::to_string(i);
    if (s.keys[i].size() != s.controlled.size())
      return Error{where + ": " + std::to_string(s.keys[i].size()) + " key rotations for " +
                   std::to_string(s.controlled.size()) + " controlled joints"};
    if (static_cast<int>(s.values[i].size()) != s.joint_count)
      return Error{where + ": " + std::to_string(s.values[i].size()) + " rotations for " +
                   std::to_string(s.joint_count) + " joints"};
    for (size_t k = 0; k < s.keys[i].size(); ++k)
      if (!usable_rotation(s.keys[i][k]))
        return Error{where + ": key rotation " + std::to_string(k) + " is not a rotation"};
    for (int j = 0; j < s.joint_count; ++j)
      if (!usable_rotation(s.values[i][j]))
        return Error{where + ": rotation of joint " + std::to_string(j) + " is not a rotation"};
  }
  return {};
}

std::unique_ptr<PoseInterpolator> make_pose_interpolator(std::string_view method) {
  if (method == "rigid") return std::make_unique<RigidInterpolator>();
  if (method == "delaunay") return std::make_unique<PoseSpaceDelaunay>();
  if (method == "rbf") return std::make_unique<PoseSpaceRbf>();
  if (method == "rbf-cubic")
    return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kCubic}, "rbf-cubic");
  if (method == "rbf-gaussian")
    return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kGaussian}, "rbf-gaussian");
  if (method == "idw") return std::make_unique<PoseSpaceIdw>();
  return nullptr;
}

std::vector<std::string> pose_interpolator_methods() {
  return {"rigid", "delaunay", "rbf", "rbf-cubic", "rbf-gaussian", "idw"};
}

std::string_view default_pose_interpolator() { return "rbf"; }

}  // namespace tangible
