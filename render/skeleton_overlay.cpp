#include "render/skeleton_overlay.h"

#include <algorithm>

namespace tangible::render {

BoneMarks bone_marks_from_plan(const Plan& plan, int joint_count) {
  BoneMarks marks;
  marks.driven.assign(static_cast<size_t>(std::max(joint_count, 0)), 0);
  marks.splitter.assign(marks.driven.size(), 0);
  for (const PlanPart& part : plan.parts) {
    if (part.joint < 0 || part.joint >= joint_count) continue;
    if (part.kind == PartKind::kJoint) marks.driven[part.joint] = 1;
    if (part.kind == PartKind::kSplitter && !part.phantom) marks.splitter[part.joint] = 1;
  }
  return marks;
}

Result<std::shared_ptr<SkeletonOverlay>> SkeletonOverlay::create() {
  auto batch = ColorBatch::create();
  if (!batch) return Error{batch.error()};
  auto overlay = std::make_shared<SkeletonOverlay>();
  overlay->batch_ = std::move(*batch);
  return overlay;
}

void SkeletonOverlay::update(const Skeleton& skeleton, const Eigen::MatrixX3d& positions, const BoneMarks& marks,
                             float bone_scale) {
  const int nj = skeleton.joint_count();
  parents_ = skeleton.parents;
  deforming_ = skeleton.deforming;
  deforming_.resize(static_cast<size_t>(nj), 1);
  positions_.resize(static_cast<size_t>(nj));
  for (int j = 0; j < nj && j < positions.rows(); ++j)
    positions_[j] = glm::vec3(positions(j, 0), positions(j, 1), positions(j, 2));
  marks_ = marks;
  marks_.driven.resize(static_cast<size_t>(nj), 0);
  marks_.splitter.resize(static_cast<size_t>(nj), 0);
  bone_scale_ = bone_scale;
}

void SkeletonOverlay::draw(const FrameContext& frame) {
  batch_.clear();
  const glm::vec4 deform_color(0.93f, 0.90f, 0.80f, opacity), control_color(0.35f, 0.60f, 1.0f, opacity * 0.8f),
      driven_color(1.0f, 0.50f, 0.08f, opacity), splitter_color(0.95f, 0.15f, 0.85f, 1.0f);
  const int nj = static_cast<int>(positions_.size());
  // Bones are tapered quads facing the camera, wide at the parent end (which way the bone points).
  for (int j = 0; j < nj; ++j) {
    const int p = parents_[j];
    if (p < 0) continue;
    const bool control = !deforming_[j];
    // Joint p's rotation turns the segment p -> j, so that segment shows whether p is driven.
    const bool driven = marks_.driven[p];
    if (control && !show_control_bones && !driven) continue;
    const glm::vec3 a = positions_[p], b = positions_[j];
    const glm::vec3 d = b - a;
    const float length = glm::length(d);
    if (length < 1e-6f) continue;
    const glm::vec3 to_eye = glm::normalize(frame.eye - 0.5f * (a + b));
    glm::vec3 side = glm::cross(d / length, to_eye);
    if (glm::length(side) < 1e-4f) continue;  // bone points at the camera
    side = glm::normalize(side);
    float width = std::clamp(0.07f * length, 0.25f * bone_scale_, 0.8f * bone_scale_);
    glm::vec4 color = control ? control_color : deform_color;
    if (control) width *= 0.6f;
    if (driven) {
      color = driven_color;
      width *= 1.6f;
    }
    const glm::vec3 a0 = a + side * width, a1 = a - side * width;
    const glm::vec3 b0 = b + side * (0.3f * width), b1 = b - side * (0.3f * width);
    batch_.triangle(a0, a1, b1, color);
    batch_.triangle(a0, b1, b0, color);
  }
  for (int j = 0; j < nj; ++j) {
    if (!deforming_[j] && !show_control_bones && !marks_.driven[j] && !marks_.splitter[j]) continue;
    if (marks_.splitter[j]) {
      batch_.point(positions_[j], splitter_color, 14.0f * frame.pixel_scale);
    } else if (marks_.driven[j]) {
      batch_.point(positions_[j], driven_color, 10.0f * frame.pixel_scale);  // the device joint's pivot
    }
    batch_.point(positions_[j], deforming_[j] ? deform_color : control_color, 5.0f * frame.pixel_scale);
  }
  glDisable(GL_DEPTH_TEST);
  batch_.draw(frame.view_projection);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace tangible::render
