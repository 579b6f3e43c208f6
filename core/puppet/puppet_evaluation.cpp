#include "core/puppet/puppet_evaluation.h"

#include <cmath>
#include <ctime>

#include "core/device/retarget.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_choice.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/puppet/puppet_effectors.h"
#include "core/rig/forward_kinematics.h"

namespace tangible {

namespace {

// The inner fills of a nested choice made from `given`: the configuration `interp` (built on `given`)
// stands for, rebuilt without each inner held-out sample (for "auto": its chosen method on its chosen
// values, not re-chosen; otherwise the outer factory or the default on the subset).
PuppetChoiceFillFactory puppet_inner_fills(const PoseInterpolator& interp, const PoseSpaceSamples& given,
                                           const PoseEvalInterpolatorFactory& outer) {
  const PoseSpaceChoice* chosen = pose_space_choice_of(interp);
  if (chosen && chosen->data.sample_count() == given.sample_count()) {
    const std::string method = chosen->method;
    const PoseSpaceSamples data = chosen->data;
    return [method, data](int i) -> Result<std::unique_ptr<PoseInterpolator>> {
      std::unique_ptr<PoseInterpolator> made = make_pose_interpolator(method);
      if (!made) return Error("unknown interpolator " + method);
      if (Status st = made->build(without_sample(data, i)); !st) return Error(st.error());
      return made;
    };
  }
  return [given, outer](int i) -> Result<std::unique_ptr<PoseInterpolator>> {
    const PoseSpaceSamples subset = without_sample(given, i);
    if (outer) return outer(subset);
    std::unique_ptr<PoseInterpolator> made = make_pose_interpolator(default_pose_interpolator());
    if (!made) return Error("no default interpolator");
    if (Status st = made->build(subset); !st) return Error(st.error());
    return made;
  };
}

Result<std::unique_ptr<PoseInterpolator>> puppet_eval_fill(const PoseSpaceSamples& samples,
                                                           const PoseEvalInterpolatorFactory& factory) {
  if (factory) return factory(samples);
  std::unique_ptr<PoseInterpolator> interp = make_pose_interpolator(default_pose_interpolator());
  if (!interp) return Error("no default interpolator");
  if (Status st = interp->build(samples); !st) return Error(st.error());
  return interp;
}

}  // namespace

Result<PoseEvalResult> evaluate_puppet_posing(const Rig& rig, const Plan& plan,
                                              const PoseEvalOptions& options) {
  const Skeleton& sk = rig.skeleton;
  const int J = sk.joint_count();
  auto rt = make_retarget(plan, sk);
  if (!rt) return Error("pose-eval: " + rt.error());
  std::vector<int> rig_sample;
  auto samples = pose_space_samples(plan, *rt, sk, rig.samples, &rig_sample);
  if (!samples) return Error("pose-eval: " + samples.error());
  if (samples->sample_count() < 2)
    return Error("pose-eval: the plan has fewer than 2 samples (leave-one-out)");
  const std::vector<PuppetEffector> effectors = puppet_effectors(plan, sk);
  if (effectors.empty()) return Error("pose-eval: the plan has no effector (no joint part)");
  const double diagonal = bind_diagonal(sk) > 0 ? bind_diagonal(sk) : 1.0;

  std::vector<int> device_free, all_free, effector_joints;
  for (int b : rt->bones)
    if (sk.parents[b] >= 0) device_free.push_back(b);
  for (int j = 0; j < J; ++j)
    if (sk.parents[j] >= 0 && (sk.deforming.empty() || sk.deforming[j])) all_free.push_back(j);
  for (const PuppetEffector& e : effectors) effector_joints.push_back(e.joint);
  const std::vector<int> residual = puppet_bones_above(sk, effector_joints);
  std::vector<Pose> sample_poses;
  for (int s = 0; s < samples->sample_count(); ++s) sample_poses.push_back(rig.samples[rig_sample[s]].pose);

  PoseEvalResult result;
  result.effectors = static_cast<int>(effectors.size());
  result.device_joints = static_cast<int>(device_free.size());
  result.free_bones = static_cast<int>(all_free.size());

  auto rigid_ik = PuppetIk::create(sk, diagonal, IkFill{});
  if (!rigid_ik) return Error(rigid_ik.error());
  PuppetIk device_ik = std::move(*rigid_ik);
  auto full = PuppetIk::create(sk, diagonal, IkFill{});
  PuppetIk full_ik = std::move(*full);
  if (Status st = device_ik.set_free(device_free); !st) return Error(st.error());
  if (Status st = full_ik.set_free(all_free); !st) return Error(st.error());

  const Pose bind = bind_pose(sk);
  Matrix4dVector sample_world, start_world;
  std::vector<IkTarget> targets(effectors.size());
  std::vector<Eigen::Quaterniond> reference(J);
  double sum_start = 0, sum_ik = 0, sum_fill = 0, sum_full = 0, sum_fill_one = 0, sum_full_one = 0;
  for (int s = 0; s < samples->sample_count(); ++s) {
    const PlanSample& ps = plan.samples[s];
    const Pose& held_out = sample_poses[s];
    forward_kinematics(sk, held_out, sample_world);
    for (size_t e = 0; e < effectors.size(); ++e)
      targets[e] = {effectors[e].joint, sample_world[effectors[e].joint].block<3, 1>(0, 3), 1.0};
    // Start: the sample's translations and scales, bind rotations, roots as in the sample.
    Pose start = held_out;
    for (int j = 0; j < J; ++j)
      if (sk.parents[j] >= 0) start.local[j].rotation = bind.local[j].rotation;
    for (int j = 0; j < J; ++j) reference[j] = start.local[j].rotation;
    forward_kinematics(sk, start, start_world);

    PoseEvalSample row;
    row.clip = ps.clip;
    row.clip_name = ps.clip_name;
    row.time = ps.time;
    row.targets = static_cast<int>(targets.size());
    row.start = puppet_pose_distance(sk, start_world, sample_world, diagonal);
    // The one-effector variant's effector: the one farthest from its target at the start.
    double farthest = -1.0;
    for (size_t e = 0; e < effectors.size(); ++e) {
      const double d = (start_world[effectors[e].joint].block<3, 1>(0, 3) - targets[e].position).norm();
      if (d > farthest) {
        farthest = d;
        row.one_effector = static_cast<int>(e);
      }
    }
    const std::span<const IkTarget> one_target(&targets[row.one_effector], 1);

    Pose p = start;
    device_ik.solve(p, reference, targets, options.ik);
    row.ik = puppet_pose_distance(sk, device_ik.world(), sample_world, diagonal);

    p = start;
    full_ik.solve(p, reference, targets, options.ik);
    row.full_ik = puppet_pose_distance(sk, full_ik.world(), sample_world, diagonal);
    p = start;
    full_ik.solve(p, reference, one_target, options.ik);
    row.full_ik_one = puppet_pose_distance(sk, full_ik.world(), sample_world, diagonal);

    // The fill, the example starts, the limits and the choice: all without the held-out sample.
    const PoseSpaceSamples others = without_sample(*samples, s);
    std::vector<Pose> other_poses = sample_poses;
    other_poses.erase(other_poses.begin() + s);
    auto interp = puppet_eval_fill(others, options.interpolator);
    if (!interp) return Error("pose-eval: sample " + std::to_string(s) + ": " + interp.error());
    result.method = std::string((*interp)->name());
    PuppetChoiceInputs inputs;
    inputs.skeleton = &sk;
    inputs.diagonal = diagonal;
    inputs.samples = &others;
    inputs.poses = other_poses;
    inputs.free_joints = device_free;
    inputs.residual_joints = residual;
    inputs.effectors = effector_joints;
    inputs.fill = puppet_inner_fills(**interp, others, options.interpolator);
    inputs.retarget = &*rt;
    inputs.device_joint = plan.kit.joint;
    auto chosen = choose_puppet_solver(inputs, options.ik, options.choice);
    if (!chosen) return Error("pose-eval: sample " + std::to_string(s) + ": " + chosen.error());
    row.displacement_weight = chosen->options.displacement_weight;
    row.limit_weight = chosen->options.limit_weight;
    row.example_starts = chosen->options.example_starts;
    IkFill fill;
    fill.interpolator = interp->get();
    fill.controlled = rt->bones;
    fill.keep_roots = true;
    fill.examples = others.keys;  // the example starts: the pose space's keys, without the held-out one
    auto filled = PuppetIk::create(sk, diagonal, std::move(fill));
    if (!filled) return Error(filled.error());
    if (Status st = filled->set_free(device_free); !st) return Error(st.error());
    if (Status st = filled->set_residual(residual); !st) return Error(st.error());
    if (Status st = filled->set_limits(puppet_sample_limits(sk, others, &*rt, plan.kit.joint)); !st)
      return Error(st.error());
    p = start;
    row.full_ik_kept = filled->solve(p, reference, targets, chosen->options).full_ik_kept;
    row.ik_fill = puppet_pose_distance(sk, filled->world(), sample_world, diagonal);
    p = start;
    filled->solve(p, reference, one_target, chosen->options);
    row.ik_fill_one = puppet_pose_distance(sk, filled->world(), sample_world, diagonal);

    sum_start += row.start * row.start;
    sum_ik += row.ik * row.ik;
    sum_fill += row.ik_fill * row.ik_fill;
    sum_full += row.full_ik * row.full_ik;
    sum_fill_one += row.ik_fill_one * row.ik_fill_one;
    sum_full_one += row.full_ik_one * row.full_ik_one;
    result.samples.push_back(std::move(row));
  }
  const double n = static_cast<double>(result.samples.size());
  result.total.start = std::sqrt(sum_start / n);
  result.total.ik = std::sqrt(sum_ik / n);
  result.total.ik_fill = std::sqrt(sum_fill / n);
  result.total.full_ik = std::sqrt(sum_full / n);
  result.total.ik_fill_one = std::sqrt(sum_fill_one / n);
  result.total.full_ik_one = std::sqrt(sum_full_one / n);
  result.total.remaining = result.total.start > 0 ? result.total.ik_fill / result.total.start : 0.0;
  result.total.remaining_one = result.total.start > 0 ? result.total.ik_fill_one / result.total.start : 0.0;

  // The choice the mouse puppet makes (from every sample), and what it costs.
  auto interp = puppet_eval_fill(*samples, options.interpolator);
  if (!interp) return Error("pose-eval: " + interp.error());
  PuppetChoiceInputs inputs;
  inputs.skeleton = &sk;
  inputs.diagonal = diagonal;
  inputs.samples = &*samples;
  inputs.poses = sample_poses;
  inputs.free_joints = device_free;
  inputs.residual_joints = residual;
  inputs.effectors = effector_joints;
  inputs.fill = puppet_inner_fills(**interp, *samples, options.interpolator);
  inputs.retarget = &*rt;
  inputs.device_joint = plan.kit.joint;
  // CPU time of this thread's process (the choice is single-threaded): on a loaded machine the wall
  // time says more about the load than about the choice.
  const std::clock_t t0 = std::clock();
  auto chosen = choose_puppet_solver(inputs, options.ik, options.choice);
  result.choice_seconds = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
  if (!chosen) return Error("pose-eval: " + chosen.error());
  result.choice = std::move(*chosen);
  return result;
}

}  // namespace tangible
