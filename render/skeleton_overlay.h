// SkeletonOverlay: a draw pass showing the joints over the mesh (drawn without depth test, X-ray style).
// Deforming bones are pale, control bones (no vertex weight: IK targets, poles) blue and thinner; bones a
// device joint drives are orange and wider, and joints where a splitter sits get a magenta marker.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/device/plan.h"
#include "core/common/result.h"
#include "core/rig/skeleton.h"
#include "render/color_batch.h"
#include "render/scene_renderer.h"

namespace tangible::render {

// Per-joint marks from a plan (both #J; 1 = marked).
struct BoneMarks {
  std::vector<uint8_t> driven;    // a joint part of the plan drives this bone
  std::vector<uint8_t> splitter;  // a (non-phantom) splitter sits on this joint
};
BoneMarks bone_marks_from_plan(const Plan& plan, int joint_count);

class SkeletonOverlay : public DrawPass {
 public:
  static Result<std::shared_ptr<SkeletonOverlay>> create();
  const char* name() const override { return "skeleton"; }

  // `positions`: #J x 3 world joint positions of the current pose; `marks` empty or #J each.
  // `bone_scale`: world width unit for bones (e.g. 1% of the character's size).
  void update(const Skeleton& skeleton, const Eigen::MatrixX3d& positions, const BoneMarks& marks, float bone_scale);
  void draw(const FrameContext& frame) override;

  bool show_control_bones = true;
  float opacity = 0.7f;

 private:
  ColorBatch batch_;
  std::vector<int> parents_;
  std::vector<uint8_t> deforming_;
  std::vector<glm::vec3> positions_;
  BoneMarks marks_;
  float bone_scale_ = 0.01f;
};

}  // namespace tangible::render
