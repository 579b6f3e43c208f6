#include "core/live/puppet_evaluation.h"

#include <cmath>

#include "core/device/retarget.h"
#include "core/live/puppet_effectors.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/rig/forward_kinematics.h"

namespace tangible {

namespace {

// RMS over deforming joints of |p - p^| / D (the plan's position error).
double puppet_position_error(const Skeleton& sk, const Matrix4dVector& a, const Matrix4dVector& b,
                             double diagonal) {
  double sum = 0.0;
  int n = 0;
  for (int j = 0; j < sk.joint_count(); ++j) {
    if (!sk.deforming.empty() && !sk.deforming[j]) continue;
    sum += (a[j].block<3, 1>(0, 3) - b[j].block<3, 1>(0, 3)).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) / diagonal : 0.0;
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

  std::vector<int> device_free, all_free;
  for (int b : rt->bones)
    if (sk.parents[b] >= 0) device_free.push_back(b);
  for (int j = 0; j < J; ++j)
    if (sk.parents[j] >= 0 && (sk.deforming.empty() || sk.deforming[j])) all_free.push_back(j);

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
  const std::vector<int> roots = sk.roots();
  Matrix4dVector sample_world, start_world;
  std::vector<IkTarget> targets(effectors.size());
  std::vector<Eigen::Quaterniond> reference(J);
  double sum_start = 0, sum_ik = 0, sum_fill = 0, sum_full = 0;
  for (int s = 0; s < samples->sample_count(); ++s) {
    const PlanSample& ps = plan.samples[s];
    const Pose& held_out = rig.samples[rig_sample[s]].pose;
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
    row.start = puppet_position_error(sk, start_world, sample_world, diagonal);

    Pose p = start;
    device_ik.solve(p, reference, targets, options.ik);
    row.ik = puppet_position_error(sk, device_ik.world(), sample_world, diagonal);

    p = start;
    full_ik.solve(p, reference, targets, options.ik);
    row.full_ik = puppet_position_error(sk, full_ik.world(), sample_world, diagonal);

    // The fill without the held-out sample.
    const PoseSpaceSamples others = without_sample(*samples, s);
    std::unique_ptr<PoseInterpolator> interp;
    if (options.interpolator) {
      auto made = options.interpolator(others);
      if (!made) return Error("pose-eval: sample " + std::to_string(s) + ": " + made.error());
      interp = std::move(*made);
    } else {
      interp = make_pose_interpolator(default_pose_interpolator());
      if (!interp) return Error("pose-eval: no default interpolator");
      if (Status st = interp->build(others); !st) return Error("pose-eval: " + st.error());
    }
    result.method = std::string(interp->name());
    IkFill fill;
    fill.interpolator = interp.get();
    fill.controlled = rt->bones;
    fill.keep_roots = true;
    fill.examples = others.keys;  // the example starts: the pose space's keys, without the held-out one
    auto filled = PuppetIk::create(sk, diagonal, std::move(fill));
    if (!filled) return Error(filled.error());
    if (Status st = filled->set_free(device_free); !st) return Error(st.error());
    p = start;
    filled->solve(p, reference, targets, options.ik);
    row.ik_fill = puppet_position_error(sk, filled->world(), sample_world, diagonal);

    sum_start += row.start * row.start;
    sum_ik += row.ik * row.ik;
    sum_fill += row.ik_fill * row.ik_fill;
    sum_full += row.full_ik * row.full_ik;
    result.samples.push_back(std::move(row));
  }
  const double n = static_cast<double>(result.samples.size());
  result.total.start = std::sqrt(sum_start / n);
  result.total.ik = std::sqrt(sum_ik / n);
  result.total.ik_fill = std::sqrt(sum_fill / n);
  result.total.full_ik = std::sqrt(sum_full / n);
  result.total.remaining = result.total.start > 0 ? result.total.ik_fill / result.total.start : 0.0;
  return result;
}

}  // namespace tangible
