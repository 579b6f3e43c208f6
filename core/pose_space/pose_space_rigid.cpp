#include "core/pose_space/pose_space_rigid.h"

namespace tangible {

Status PoseSpaceRigid::build(const PoseSpaceSamples& samples) {
  Result<RotationBlend> b = make_rotation_blend(samples);
  if (!b) return Error{b.error()};
  blend_ = std::move(*b);
  return {};
}

void PoseSpaceRigid::query(std::span<const Eigen::Quaterniond> controlled,
                           std::span<Eigen::Quaterniond> local_out) const {
  for (int j = 0; j < blend_.joint_count; ++j) local_out[j] = blend_.rest[j];
  for (size_t k = 0; k < blend_.controlled.size(); ++k) local_out[blend_.controlled[k]] = controlled[k];
}

}  // namespace tangible
