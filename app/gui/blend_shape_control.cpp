#include "app/gui/blend_shape_control.h"

#include <algorithm>

#include "core/rig/morph_targets.h"

namespace tangible::app {

bool morph_only(const Rig& rig) { return rig.report.morph_only && rig.mesh.morph_channel_count() > 0; }

std::string morph_channel_name(const SkinnedMesh& mesh, int channel) {
  for (size_t g = 0; g < mesh.morphs.size(); ++g) {
    const int first = first_morph_channel(mesh.morphs, static_cast<int>(g));
    const int k = channel - first;
    if (k >= 0 && k < static_cast<int>(mesh.morphs[g].targets.size())) return mesh.morphs[g].targets[k].name;
  }
  return "";
}

void BlendShapeControl::reset(const Rig* rig) {
  rig_channels_ = rig ? rig->mesh.morph_channel_count() : 0;
  mapping = {};
  unsaved = false;
  sliders.clear();
  shown_ = rig ? default_morph_weights(rig->mesh.morphs) : std::vector<float>{};
  source_angles_.clear();
  pinned_.assign(static_cast<size_t>(rig_channels_), 0);
  pinned_weight_.assign(static_cast<size_t>(rig_channels_), 0.0f);
  mapping_error_.clear();
  last_fit_.reset();
}

void BlendShapeControl::mapping_changed() {
  unsaved = true;
  const Status s = check_morph_mapping(mapping, rig_channels_);
  mapping_error_ = s ? std::string() : s.error();
}

void BlendShapeControl::plan_changed(const Plan* plan) {
  const Status s = check_morph_mapping(mapping, rig_channels_, plan);
  mapping_error_ = s ? std::string() : s.error();
}

Status BlendShapeControl::restore(const Rig& rig, const Plan* plan, const MorphMapping& saved,
                                  const std::string& where) {
  const int channels = rig.mesh.morph_channel_count();
  Status s = check_morph_mapping(saved, channels, plan);
  for (size_t i = 0; s && i < saved.sources.size(); ++i)
    if (saved.sources[i].kind == MorphSourceKind::kPoseJoint &&
        saved.sources[i].index >= rig.skeleton.joint_count())
      s = Error{"morph mapping: sources[" + std::to_string(i) + "].index: the character has no joint " +
                std::to_string(saved.sources[i].index) + " (it has " +
                std::to_string(rig.skeleton.joint_count()) + ")"};
  if (!s) return Error{where + ": " + s.error()};
  mapping = saved;
  mapping_error_.clear();
  unsaved = false;
  return {};
}

JointAngles& BlendShapeControl::slider(int index) {
  if (index >= static_cast<int>(sliders.size())) sliders.resize(static_cast<size_t>(index) + 1);
  return sliders[static_cast<size_t>(std::max(index, 0))];
}

void BlendShapeControl::pin(int channel, float weight) {
  if (channel < 0 || channel >= rig_channels_) return;
  pinned_[channel] = 1;
  pinned_weight_[channel] = std::clamp(weight, 0.0f, 1.0f);
}

void BlendShapeControl::release(int channel) {
  if (channel >= 0 && channel < rig_channels_) pinned_[channel] = 0;
}

void BlendShapeControl::release_all() { std::fill(pinned_.begin(), pinned_.end(), 0); }

bool BlendShapeControl::pinned(int channel) const {
  return channel >= 0 && channel < rig_channels_ && pinned_[channel] != 0;
}

int BlendShapeControl::pinned_count() const {
  return static_cast<int>(std::count(pinned_.begin(), pinned_.end(), uint8_t{1}));
}

JointAngles BlendShapeControl::read_source(const Rig& rig, const Plan* plan, const MorphSource& source,
                                           const Pose& pose) const {
  const auto angles_at = [&](const MorphFitJoint& fj) {
    if (fj.joint < 0 || static_cast<size_t>(fj.joint) >= pose.local.size()) return JointAngles{};
    const Eigen::Quaterniond r = (fj.pre.normalized().conjugate() * pose.local[fj.joint].rotation.normalized() *
                                  fj.post.normalized().conjugate())
                                     .normalized();
    return joint_angles_from_rotation(r);
  };
  switch (source.kind) {
    case MorphSourceKind::kSlider:
      return source.index < static_cast<int>(sliders.size()) ? sliders[source.index] : JointAngles{};
    case MorphSourceKind::kPoseJoint:
      if (source.index >= rig.skeleton.joint_count()) return {};
      return angles_at(morph_fit_joint_of_skeleton(rig.skeleton, source.index));
    case MorphSourceKind::kPlanJoint: {
      if (!plan) return {};
      auto fj = morph_fit_joint_of_plan(*plan, source.index);
      return fj ? angles_at(*fj) : JointAngles{};
    }
    case MorphSourceKind::kFreeJoint:
      return source.index < static_cast<int>(free_joints.size()) ? free_joints[source.index] : JointAngles{};
  }
  return {};
}

void BlendShapeControl::apply(const Rig& rig, const Plan* plan, Pose& pose) {
  const int channels = rig.mesh.morph_channel_count();
  if (channels != rig_channels_) reset(&rig);  // another character without a reset: start clean
  if (channels == 0) {
    pose.weights.clear();
    shown_.clear();
    return;
  }
  if (static_cast<int>(pose.weights.size()) != channels) pose.weights = default_morph_weights(rig.mesh.morphs);
  source_angles_.resize(mapping.sources.size());
  for (size_t s = 0; s < mapping.sources.size(); ++s)
    source_angles_[s] = read_source(rig, plan, mapping.sources[s], pose);
  if (mapping_error_.empty() && !mapping.rows.empty()) {
    if (Status s = evaluate_morph_mapping(mapping, source_angles_, pose.weights); !s) mapping_error_ = s.error();
  }
  for (int c = 0; c < channels; ++c)
    if (pinned_[c]) pose.weights[c] = pinned_weight_[c];
  shown_ = pose.weights;
}

Status BlendShapeControl::propose(const Rig& rig, const MorphSource& source, const MorphFitJoint& joint) {
  Result<MorphFit> fit = Error{"morph proposal: nothing to fit"};
  if (rig.skeleton.joint_count() == 0 || joint.joint < 0) {
    // Nothing in the pose to read (a morph-only rig, a slider): the paper's layout on the source.
    MorphFit f;
    f.mapping = default_morph_mapping(rig.mesh.morph_channel_count(), source);
    f.channel_rms.assign(static_cast<size_t>(rig.mesh.morph_channel_count()), 0.0);
    fit = std::move(f);
  } else {
    fit = propose_morph_mapping(rig, source, joint);
  }
  if (!fit) return Error{fit.error()};
  if (fit->fitted && fit->mapping.rows.empty()) {
    // The clips hold every blend shape still (weight tracks at a constant): nothing to learn from them, so
    // the paper's layout, keeping the fit's numbers (how many samples, their error: 0).
    fit->mapping = default_morph_mapping(rig.mesh.morph_channel_count(), source);
    fit->fitted = false;
  }
  // Replace the rows of `source` with the proposal's (its one source), keep the rest.
  const int index = find_or_add_morph_source(mapping, source);
  mapping.rows.erase(std::remove_if(mapping.rows.begin(), mapping.rows.end(),
                                    [&](const MorphMappingRow& r) { return r.source == index; }),
                     mapping.rows.end());
  for (MorphMappingRow row : fit->mapping.rows) {
    row.source = index;
    mapping.rows.push_back(row);
  }
  last_fit_ = std::move(fit.value());
  mapping_changed();
  return {};
}

int find_or_add_morph_source(MorphMapping& mapping, const MorphSource& source) {
  for (size_t i = 0; i < mapping.sources.size(); ++i)
    if (mapping.sources[i] == source) return static_cast<int>(i);
  mapping.sources.push_back(source);
  return static_cast<int>(mapping.sources.size()) - 1;
}

void remove_morph_source(MorphMapping& mapping, int index) {
  if (index < 0 || index >= static_cast<int>(mapping.sources.size())) return;
  mapping.rows.erase(std::remove_if(mapping.rows.begin(), mapping.rows.end(),
                                    [&](const MorphMappingRow& r) { return r.source == index; }),
                     mapping.rows.end());
  for (MorphMappingRow& r : mapping.rows)
    if (r.source > index) --r.source;
  mapping.sources.erase(mapping.sources.begin() + index);
}

}  // namespace tangible::app
