#include "core/pose_space/pose_space_samples.h"

#include <cmath>
#include <string>

#include "core/reduction/pose_error.h"
#include "core/reduction/pose_fit.h"

namespace tangible {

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
