#include "core/pose_space/pose_space_samples.h"

#include <cmath>
#include <string>

#include "core/reduction/pose_error.h"
#include "core/reduction/pose_fit.h"
#include "core/rig/transform.h"

namespace tangible {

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

Result<PoseSpaceSamples> pose_space_samples(const Plan& plan, const Retarget& retarget,
                                            const Skeleton& skeleton,
                                            const std::vector<SamplePose>& rig_samples,
                                            std::vector<int>* rig_sample,
                                            const PoseSpaceSampleOptions& options) {
  PoseSpaceSamples out;
  out.joint_count = skeleton.joint_count();
  out.controlled = retarget.bones;
  out.rest.resize(out.joint_count);
  for (int j = 0; j < out.joint_count; ++j) out.rest[j] = skeleton.bind_local[j].rotation;
  // Fill only joints with no controlled joint in their subtree (children after parents: one reverse pass).
  out.fill.assign(out.joint_count, 1);
  for (int b : retarget.bones) out.fill[b] = 0;
  if (options.fill == PoseSpaceFill::kLeaves) {
    for (int j = out.joint_count - 1; j >= 0; --j) {
      const int p = skeleton.parents[j];
      if (p >= 0 && !out.fill[j]) out.fill[p] = 0;
    }
  }
  // Refit: uniform weights on the deforming joints (the position error's), with markers for twist.
  ErrorModelOptions model_options;
  model_options.attach_satellites = options.attach_satellites;
  std::vector<double> weights(out.joint_count);
  for (int j = 0; j < out.joint_count; ++j) weights[j] = skeleton.deforming[j] ? 1.0 : 0.0;
  const ErrorModel model = options.values == PoseSpaceValues::kRefit
                               ? make_error_model(skeleton, weights, model_options)
                               : ErrorModel{};
  std::vector<uint8_t> free(out.joint_count, 0);
  for (int j = 0; j < out.joint_count; ++j) free[j] = out.fill[j] && skeleton.parents[j] >= 0;
  Skeleton held = skeleton;  // bind rotations of the controlled joints = the device's, per sample
  if (rig_sample) rig_sample->clear();
  for (size_t i = 0; i < plan.samples.size(); ++i) {
    const PlanSample& ps = plan.samples[i];
    const std::string where =
        "plan: samples/" + std::to_string(i) + " (" + ps.clip_name + " at " + std::to_string(ps.time) + " s)";
    int found = -1;
    for (size_t k = 0; k < rig_samples.size() && found < 0; ++k)
      if (rig_samples[k].clip == ps.clip && std::abs(rig_samples[k].time - ps.time) <= 1e-6)
        found = static_cast<int>(k);
    if (found < 0) return Error{where + ": the rig has no sample pose of that clip and time"};
    const Pose& pose = rig_samples[found].pose;
    if (static_cast<int>(pose.local.size()) != out.joint_count)
      return Error{where + ": the rig sample has " + std::to_string(pose.local.size()) +
                   " joints, the skeleton " + std::to_string(out.joint_count)};
    if (Status s = check_device_rotations(retarget, ps.device_rotations, where); !s) return Error{s.error()};
    std::vector<Eigen::Quaterniond> key(retarget.bones.size());
    retarget_driven(retarget, ps.device_rotations, key);
    std::vector<Eigen::Quaterniond> value(out.joint_count);
    for (int j = 0; j < out.joint_count; ++j) value[j] = pose.local[j].rotation;
    if (options.values == PoseSpaceValues::kRefit) {
      for (size_t k = 0; k < key.size(); ++k) held.bind_local[retarget.bones[k]].rotation = key[k];
      const SampleTargets targets = make_sample_targets(held, model, pose, options.attach_satellites);
      std::vector<Eigen::Quaterniond> fitted;
      const std::vector<Eigen::Quaterniond> start = value;
      fit_pose(held, model, targets, free, PoseFitOptions{}, &fitted, &start);
      for (int j = 0; j < out.joint_count; ++j)
        if (free[j]) value[j] = fitted[j];
    }
    out.keys.push_back(std::move(key));
    out.values.push_back(std::move(value));
    if (rig_sample) rig_sample->push_back(found);
  }
  return out;
}

PoseSpaceSamples without_sample(const PoseSpaceSamples& samples, int left_out) {
  PoseSpaceSamples out;
  out.joint_count = samples.joint_count;
  out.controlled = samples.controlled;
  out.rest = samples.rest;
  out.fill = samples.fill;
  for (int s = 0; s < samples.sample_count(); ++s) {
    if (s == left_out) continue;
    out.keys.push_back(samples.keys[s]);
    out.values.push_back(samples.values[s]);
  }
  return out;
}

}  // namespace tangible
