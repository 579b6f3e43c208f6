#include "core/pose_space/pose_space_samples.h"

#include <cmath>
#include <string>

#include "core/pose_space/pose_space_measure.h"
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

Status validate_measure(const PoseSpaceSamples& s) {
  if (Status st = validate(s); !st) return st;
  if (!s.measure) return {};
  const std::string what = "pose-space samples";
  const PoseSpaceMeasure& m = *s.measure;
  if (static_cast<int>(s.measure_index.size()) != s.sample_count())
    return Error{what + ": " + std::to_string(s.measure_index.size()) + " measuring indices for " +
                 std::to_string(s.sample_count()) + " samples"};
  if (m.skeleton.joint_count() != s.joint_count || static_cast<int>(m.leaf.size()) != s.joint_count)
    return Error{what + ": measuring data for " + std::to_string(m.skeleton.joint_count()) +
                 " joints, not " + std::to_string(s.joint_count)};
  if (static_cast<int>(m.truth.size()) != m.sample_count())
    return Error{what + ": measuring data with " + std::to_string(m.truth.size()) + " true poses for " +
                 std::to_string(m.sample_count()) + " samples"};
  for (size_t k = 0; k < s.measure_index.size(); ++k) {
    const int i = s.measure_index[k];
    if (i < 0 || i >= m.sample_count())
      return Error{what + ": sample " + std::to_string(k) + ": measuring index " + std::to_string(i) +
                   " outside its " + std::to_string(m.sample_count()) + " samples"};
  }
  for (const PoseSpaceValueSource& v : m.sources)
    if (static_cast<int>(v.values.size()) != m.sample_count() ||
        static_cast<int>(v.defined.size()) != s.joint_count)
      return Error{what + ": measuring values '" + v.name + "' of another size"};
  return {};
}

namespace {

// Joints a fill set fills: every joint that is not controlled, or (leaves) only those with no controlled
// joint in their subtree (children after parents: one reverse pass).
std::vector<uint8_t> pose_space_fill_flags(const Skeleton& skeleton, const Retarget& retarget,
                                           PoseSpaceFill fill) {
  std::vector<uint8_t> flags(skeleton.joint_count(), 1);
  for (int b : retarget.bones) flags[b] = 0;
  if (fill == PoseSpaceFill::kLeaves) {
    for (int j = skeleton.joint_count() - 1; j >= 0; --j) {
      const int p = skeleton.parents[j];
      if (p >= 0 && !flags[j]) flags[p] = 0;
    }
  }
  return flags;
}

// Whether two fill sets free the same joints for a refit (roots are never free).
bool refit_frees_same_joints(const Skeleton& skeleton, const std::vector<uint8_t>& a,
                             const std::vector<uint8_t>& b) {
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (skeleton.parents[j] >= 0 && (a[j] != 0) != (b[j] != 0)) return false;
  return true;
}

// The values of one sample: its true rotations, the filled joints refitted when `refit`.
std::vector<Eigen::Quaterniond> pose_space_sample_values(const Skeleton& held, const ErrorModel& model,
                                                         const Pose& pose, const std::vector<uint8_t>& fill,
                                                         bool refit, bool attach) {
  const int J = held.joint_count();
  std::vector<Eigen::Quaterniond> value(J);
  for (int j = 0; j < J; ++j) value[j] = pose.local[j].rotation;
  if (!refit) return value;
  std::vector<uint8_t> free(J, 0);
  for (int j = 0; j < J; ++j) free[j] = fill[j] && held.parents[j] >= 0;
  const SampleTargets targets = make_sample_targets(held, model, pose, attach);
  std::vector<Eigen::Quaterniond> fitted;
  const std::vector<Eigen::Quaterniond> start = value;
  fit_pose(held, model, targets, free, PoseFitOptions{}, &fitted, &start);
  for (int j = 0; j < J; ++j)
    if (free[j]) value[j] = fitted[j];
  return value;
}

}  // namespace

Result<PoseSpaceSamples> pose_space_samples(const Plan& plan, const Retarget& retarget,
                                            const Skeleton& skeleton,
                                            const std::vector<SamplePose>& rig_samples,
                                            std::vector<int>* rig_sample,
                                            const PoseSpaceSampleOptions& options) {
  PoseSpaceSamples out;
  const int J = skeleton.joint_count();
  out.joint_count = J;
  out.controlled = retarget.bones;
  out.rest.resize(J);
  for (int j = 0; j < J; ++j) out.rest[j] = skeleton.bind_local[j].rotation;
  out.fill = pose_space_fill_flags(skeleton, retarget, options.fill);
  const bool refit = options.values == PoseSpaceValues::kRefit;
  // Refit: uniform weights on the deforming joints (the position error's), with markers for twist.
  ErrorModelOptions model_options;
  model_options.attach_satellites = options.attach_satellites;
  std::vector<double> weights(J);
  for (int j = 0; j < J; ++j) weights[j] = skeleton.deforming[j] ? 1.0 : 0.0;
  const ErrorModel model =
      refit || options.measure ? make_error_model(skeleton, weights, model_options) : ErrorModel{};
  std::shared_ptr<PoseSpaceMeasure> measure;
  if (options.measure) {
    measure = std::make_shared<PoseSpaceMeasure>();
    measure->skeleton = skeleton;
    // interp-eval's position error: every joint weighted alike (only the deforming ones count).
    measure->model = make_error_model(skeleton, std::vector<double>(J, 1.0), model_options);
    measure->attach_satellites = options.attach_satellites;
    measure->leaf = pose_space_fill_flags(skeleton, retarget, PoseSpaceFill::kLeaves);
    for (const char* name : {"refit:leaves", "refit:all", "sample"}) {
      PoseSpaceValueSource source;
      source.name = name;
      source.defined = pose_space_fill_flags(
          skeleton, retarget, source.name == "refit:leaves" ? PoseSpaceFill::kLeaves : PoseSpaceFill::kAll);
      for (int j = 0; j < J; ++j)
        if (skeleton.parents[j] < 0) source.defined[j] = 0;  // roots take the sample's placement
      measure->sources.push_back(std::move(source));
    }
  }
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
    if (static_cast<int>(pose.local.size()) != J)
      return Error{where + ": the rig sample has " + std::to_string(pose.local.size()) +
                   " joints, the skeleton " + std::to_string(J)};
    if (Status s = check_device_rotations(retarget, ps.device_rotations, where); !s) return Error{s.error()};
    std::vector<Eigen::Quaterniond> key(retarget.bones.size());
    retarget_driven(retarget, ps.device_rotations, key);
    for (size_t k = 0; k < key.size(); ++k) held.bind_local[retarget.bones[k]].rotation = key[k];
    std::vector<Eigen::Quaterniond> value =
        pose_space_sample_values(held, model, pose, out.fill, refit, options.attach_satellites);
    if (measure) {
      measure->poses.push_back(pose);
      std::vector<Eigen::Quaterniond> truth_rotations(J);
      for (int j = 0; j < J; ++j) truth_rotations[j] = pose.local[j].rotation;
      Matrix4dVector truth;
      device_pose_world(skeleton, measure->model, pose, truth_rotations, options.attach_satellites, truth);
      measure->truth.push_back(std::move(truth));
      for (PoseSpaceValueSource& source : measure->sources) {
        const bool source_refit = source.name != "sample";
        if (source_refit == refit && (!refit || refit_frees_same_joints(skeleton, source.defined, out.fill)))
          source.values.push_back(value);  // the same values as the samples' own
        else
          source.values.push_back(pose_space_sample_values(held, model, pose, source.defined, source_refit,
                                                           options.attach_satellites));
      }
      out.measure_index.push_back(static_cast<int>(i));
    }
    out.keys.push_back(std::move(key));
    out.values.push_back(std::move(value));
    if (rig_sample) rig_sample->push_back(found);
  }
  out.measure = std::move(measure);
  return out;
}

PoseSpaceSamples without_sample(const PoseSpaceSamples& samples, int left_out) {
  PoseSpaceSamples out;
  out.joint_count = samples.joint_count;
  out.controlled = samples.controlled;
  out.rest = samples.rest;
  out.fill = samples.fill;
  out.measure = samples.measure;
  for (int s = 0; s < samples.sample_count(); ++s) {
    if (s == left_out) continue;
    out.keys.push_back(samples.keys[s]);
    out.values.push_back(samples.values[s]);
    if (s < static_cast<int>(samples.measure_index.size()))
      out.measure_index.push_back(samples.measure_index[s]);
  }
  return out;
}

}  // namespace tangible
