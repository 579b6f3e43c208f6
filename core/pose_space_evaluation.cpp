#include "core/pose_space_evaluation.h"

#include <cmath>
#include <memory>

#include "core/pose_interpolator.h"
#include "core/pose_space_samples.h"
#include "core/retarget.h"

namespace tangible {
namespace {

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

Result<PoseSpaceEvalReport> evaluate_pose_space(const Plan& plan, const Rig& rig, const PoseSpaceEvalOptions& options) {
  const Skeleton& sk = rig.skeleton;
  PoseSpaceEvalReport report;
  report.methods = options.methods;
  for (const std::string& m : options.methods)
    if (!make_pose_interpolator(m)) return Error{"interp-eval: unknown method '" + m + "'"};
  Result<Retarget> retarget = make_retarget(plan, sk);
  if (!retarget) return Error{retarget.error()};
  std::vector<int> rig_sample;
  Result<PoseSpaceSamples> all = pose_space_samples(plan, *retarget, sk, rig.samples, &rig_sample);
  if (!all) return Error{all.error()};
  const int S = all->sample_count();
  if (S < 2) return Error{"interp-eval: leave-one-out needs at least 2 samples, the plan has " + std::to_string(S)};

  ErrorModelOptions model_options;
  model_options.attach_satellites = options.attach_satellites;
  const ErrorModel model = make_error_model(sk, std::vector<double>(sk.joint_count(), 1.0), model_options);
  // The same model restricted to deforming joints that the device does not drive.
  ErrorModel filled_model = model;
  for (int b : retarget->bones) filled_model.deforming[b] = 0;
  report.controlled = static_cast<int>(retarget->bones.size());
  for (int j = 0; j < sk.joint_count(); ++j) report.filled_deforming += filled_model.deforming[j] != 0;

  const int M = static_cast<int>(options.methods.size());
  std::vector<std::vector<double>> errors(M), errors_filled(M);
  Matrix4dVector truth, produced;
  std::vector<std::unique_ptr<PoseInterpolator>> methods;
  for (const std::string& m : options.methods) methods.push_back(make_pose_interpolator(m));
  for (int s = 0; s < S; ++s) {
    const Pose& sample = rig.samples[rig_sample[s]].pose;
    const PlanSample& ps = plan.samples[s];
    PoseSpaceEvalSample row;
    row.plan_sample = s;
    row.clip_name = ps.clip_name;
    row.time = ps.time;
    row.plan_position_error = ps.position_error;
    device_pose_world(sk, model, sample, all->values[s], options.attach_satellites, truth);
    const PoseSpaceSamples others = without_sample(*all, s);
    for (int m = 0; m < M; ++m) {
      if (Status st = methods[m]->build(others); !st)
        return Error{"interp-eval: " + options.methods[m] + " without sample " + std::to_string(s) + ": " + st.error()};
      std::vector<Eigen::Quaterniond> q(sk.joint_count());
      methods[m]->query(all->keys[s], q);
      // Roots take their placement from the sample (pose_error.h): say so in the produced pose too, so
      // that it can be checked from the rotations alone.
      for (int j = 0; j < sk.joint_count(); ++j)
        if (sk.parents[j] < 0) q[j] = sample.local[j].rotation;
      device_pose_world(sk, model, sample, q, options.attach_satellites, produced);
      row.error.push_back(position_error(model, produced, truth));
      row.error_filled.push_back(position_error(filled_model, produced, truth));
      errors[m].push_back(row.error.back());
      errors_filled[m].push_back(row.error_filled.back());
      if (options.methods[m] == "rigid")
        report.rigid_vs_plan = std::max(report.rigid_vs_plan, std::abs(row.error.back() - ps.position_error));
      row.rotations.push_back(std::move(q));
    }
    report.samples.push_back(std::move(row));
  }
  for (int m = 0; m < M; ++m) {
    report.total.push_back(rms(errors[m]));
    report.total_filled.push_back(rms(errors_filled[m]));
  }
  return report;
}

}  // namespace tangible
