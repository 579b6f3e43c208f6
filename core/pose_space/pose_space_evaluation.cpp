#include "core/pose_space/pose_space_evaluation.h"

#include <cmath>
#include <memory>

#include "core/device/retarget.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_choice.h"
#include "core/pose_space/pose_space_samples.h"

namespace tangible {
namespace {

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

Result<PoseSpaceEvalMethod> parse_eval_method(const std::string& text) {
  PoseSpaceEvalMethod m;
  m.label = text;
  std::vector<std::string> parts{""};
  for (char c : text) {
    if (c == ':')
      parts.emplace_back();
    else
      parts.back().push_back(c);
  }
  if (parts.size() > 3) return Error{"method '" + text + "': expected METHOD[:sample|refit[:all|leaves]]"};
  m.interpolator = parts[0];
  if (m.interpolator == "auto") {
    // The choice makes its own values and fill set; "auto:seen" is the choice made once from ALL samples
    // (the held-out one included) and then measured as a fixed configuration: a yardstick, not a result.
    m.data.measure = true;
    if (parts.size() == 2 && parts[1] == "seen") {
      m.seen = true;
      return m;
    }
    if (parts.size() > 1) return Error{"method '" + text + "': auto takes no value source (auto, auto:seen)"};
    return m;
  }
  m.data.measure = false;
  if (!make_pose_interpolator(m.interpolator))
    return Error{"method '" + text + "': unknown interpolator '" + parts[0] + "'"};
  if (parts.size() > 1) {
    if (parts[1] == "sample")
      m.data.values = PoseSpaceValues::kSample;
    else if (parts[1] == "refit")
      m.data.values = PoseSpaceValues::kRefit;
    else
      return Error{"method '" + text + "': unknown value source '" + parts[1] + "' (sample, refit)"};
  }
  if (parts.size() > 2) {
    if (parts[2] == "all")
      m.data.fill = PoseSpaceFill::kAll;
    else if (parts[2] == "leaves")
      m.data.fill = PoseSpaceFill::kLeaves;
    else
      return Error{"method '" + text + "': unknown fill set '" + parts[2] + "' (all, leaves)"};
  }
  return m;
}

std::vector<std::string> default_eval_methods() {
  return {"rigid",
          "auto",
          "auto:seen",
          "delaunay:sample:all",
          "delaunay:sample:leaves",
          "delaunay:refit:leaves",
          "rbf:sample:leaves",
          "rbf:refit:leaves",
          "rbf:refit:all",
          "rbf-gaussian:refit:leaves",
          "rbf-gaussian:refit:all",
          "idw:refit:leaves",
          "idw:refit:all",
          "rbf-smooth-0.01:refit:all"};
}

Result<PoseSpaceEvalReport> evaluate_pose_space(const Plan& plan, const Rig& rig,
                                                const PoseSpaceEvalOptions& options) {
  const Skeleton& sk = rig.skeleton;
  PoseSpaceEvalReport report;
  report.methods = options.methods;
  std::vector<PoseSpaceEvalMethod> specs;
  for (const std::string& m : options.methods) {
    Result<PoseSpaceEvalMethod> spec = parse_eval_method(m);
    if (!spec) return Error{"interp-eval: " + spec.error()};
    spec->data.attach_satellites = options.attach_satellites;
    specs.push_back(*spec);
  }
  Result<Retarget> retarget = make_retarget(plan, sk);
  if (!retarget) return Error{retarget.error()};
  std::vector<int> rig_sample;
  // Sample data per configuration (the refit is done once per sample, not once per left-out sample).
  const int M = static_cast<int>(specs.size());
  std::vector<PoseSpaceSamples> data(M);
  for (int m = 0; m < M; ++m) {
    bool reused = false;
    for (int k = 0; k < m && !reused; ++k)
      if (specs[k].data.values == specs[m].data.values && specs[k].data.fill == specs[m].data.fill &&
          specs[k].data.measure == specs[m].data.measure)
        data[m] = data[k], reused = true;
    if (reused) continue;
    Result<PoseSpaceSamples> all =
        pose_space_samples(plan, *retarget, sk, rig.samples, &rig_sample, specs[m].data);
    if (!all) return Error{all.error()};
    data[m] = std::move(*all);
  }
  if (M == 0) return report;
  const int S = data[0].sample_count();
  if (S < 2)
    return Error{"interp-eval: leave-one-out needs at least 2 samples, the plan has " + std::to_string(S)};

  ErrorModelOptions model_options;
  model_options.attach_satellites = options.attach_satellites;
  const ErrorModel model = make_error_model(sk, std::vector<double>(sk.joint_count(), 1.0), model_options);
  // The same model restricted to deforming joints with no driven joint below them (the "detail"
  // bones: tail, ears, toes): the same set for every method.
  PoseSpaceSampleOptions leaves;
  leaves.fill = PoseSpaceFill::kLeaves;
  leaves.values = PoseSpaceValues::kSample;
  leaves.measure = false;
  Result<PoseSpaceSamples> leaf_data = pose_space_samples(plan, *retarget, sk, rig.samples, nullptr, leaves);
  if (!leaf_data) return Error{leaf_data.error()};
  ErrorModel filled_model = model;
  for (int j = 0; j < sk.joint_count(); ++j)
    filled_model.deforming[j] = model.deforming[j] && leaf_data->fill[j];
  report.controlled = static_cast<int>(retarget->bones.size());
  for (int j = 0; j < sk.joint_count(); ++j) report.filled_deforming += filled_model.deforming[j] != 0;

  std::vector<std::vector<double>> errors(M), errors_filled(M);
  Matrix4dVector truth, produced;
  std::vector<std::unique_ptr<PoseInterpolator>> methods;
  // "auto:seen": the choice from all samples, then its configuration rebuilt without each held-out sample.
  std::vector<PoseSpaceSamples> seen_data(M);
  for (int m = 0; m < M; ++m) {
    if (specs[m].interpolator == "auto") {
      Result<PoseSpaceChoice> c = choose_pose_space(data[m]);
      if (!c) return Error{"interp-eval: auto: " + c.error()};
      report.chosen = c->label;
      report.chosen_loo_error = c->loo_error;
      report.chosen_residual = c->sample_residual;
      if (specs[m].seen) {
        seen_data[m] = c->data;
        methods.push_back(make_pose_interpolator(c->method));
        continue;
      }
    }
    methods.push_back(make_pose_interpolator(specs[m].interpolator));
  }
  for (int s = 0; s < S; ++s) {
    const Pose& sample = rig.samples[rig_sample[s]].pose;
    const PlanSample& ps = plan.samples[s];
    PoseSpaceEvalSample row;
    row.plan_sample = s;
    row.clip_name = ps.clip_name;
    row.time = ps.time;
    row.plan_position_error = ps.position_error;
    std::vector<Eigen::Quaterniond> true_rotations(sk.joint_count());
    for (int j = 0; j < sk.joint_count(); ++j) true_rotations[j] = sample.local[j].rotation;
    device_pose_world(sk, model, sample, true_rotations, options.attach_satellites, truth);
    for (int m = 0; m < M; ++m) {
      const PoseSpaceSamples others = without_sample(specs[m].seen ? seen_data[m] : data[m], s);
      if (Status st = methods[m]->build(others); !st)
        return Error{"interp-eval: " + options.methods[m] + " without sample " + std::to_string(s) + ": " +
                     st.error()};
      const PoseSpaceChoice* held_out_choice = pose_space_choice_of(*methods[m]);
      row.chosen.push_back(held_out_choice ? held_out_choice->label : std::string());
      std::vector<Eigen::Quaterniond> q(sk.joint_count());
      methods[m]->query(data[m].keys[s], q);
      // Roots take their placement from the sample (pose_error.h): say so in the produced pose too, so
      // that it can be checked from the rotations alone.
      for (int j = 0; j < sk.joint_count(); ++j)
        if (sk.parents[j] < 0) q[j] = sample.local[j].rotation;
      device_pose_world(sk, model, sample, q, options.attach_satellites, produced);
      row.error.push_back(position_error(model, produced, truth));
      row.error_filled.push_back(position_error(filled_model, produced, truth));
      errors[m].push_back(row.error.back());
      errors_filled[m].push_back(row.error_filled.back());
      if (specs[m].interpolator == "rigid")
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
