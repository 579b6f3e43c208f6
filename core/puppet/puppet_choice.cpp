#include "core/puppet/puppet_choice.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/rig/forward_kinematics.h"

namespace tangible {

double puppet_pose_distance(const Skeleton& sk, const Matrix4dVector& a, const Matrix4dVector& b,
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

PuppetJointLimits puppet_sample_limits(const Skeleton& skeleton, const PoseSpaceSamples& samples,
                                       const Retarget* retarget, const JointType& device_joint) {
  PuppetJointLimits limits = puppet_joint_limits(skeleton, samples.values);
  if (retarget) puppet_add_device_stops(limits, skeleton, *retarget, device_joint);
  return limits;
}

std::vector<int> puppet_bones_above(const Skeleton& sk, std::span<const int> targets) {
  const int J = sk.joint_count();
  std::vector<uint8_t> above(J, 0);
  for (int t : targets) {
    if (t < 0 || t >= J) continue;
    for (int j = sk.parents[t]; j >= 0; j = sk.parents[j]) above[j] = 1;
  }
  std::vector<int> out;
  for (int j = 0; j < J; ++j)
    if (above[j] && sk.parents[j] >= 0 && (sk.deforming.empty() || sk.deforming[j])) out.push_back(j);
  return out;
}

Result<PuppetSolverChoice> choose_puppet_solver(const PuppetChoiceInputs& in, const IkOptions& base,
                                                const PuppetChoiceOptions& options) {
  if (!in.skeleton || !in.samples || !in.fill) return Error("puppet choice: missing inputs");
  const Skeleton& sk = *in.skeleton;
  const int S = in.samples->sample_count();
  if (static_cast<int>(in.poses.size()) != S)
    return Error("puppet choice: " + std::to_string(in.poses.size()) + " poses for " + std::to_string(S) +
                 " samples");
  PuppetSolverChoice choice;
  choice.options = base;
  for (double k : options.displacement_weights)
    for (double l : options.limit_weights)
      for (int x : options.example_starts) choice.candidates.push_back({k, l, x, 0.0});
  if (S < 3 || choice.candidates.size() < 2) return choice;

  const int J = sk.joint_count();
  const Pose bind = bind_pose(sk);
  std::vector<double> sum(choice.candidates.size(), 0.0);
  Matrix4dVector truth;
  std::vector<IkTarget> targets(in.effectors.size());
  std::vector<Eigen::Quaterniond> reference(J);
  const int H = std::min(S, std::max(1, options.max_held_out));
  for (int h = 0; h < H; ++h) {
    const int i = static_cast<int>((static_cast<long long>(h) * S) / H);
    const Pose& held_out = in.poses[i];
    forward_kinematics(sk, held_out, truth);
    for (size_t e = 0; e < in.effectors.size(); ++e)
      targets[e] = {in.effectors[e], truth[in.effectors[e]].block<3, 1>(0, 3), 1.0};
    Pose start = held_out;
    for (int j = 0; j < J; ++j)
      if (sk.parents[j] >= 0) start.local[j].rotation = bind.local[j].rotation;
    for (int j = 0; j < J; ++j) reference[j] = start.local[j].rotation;
    const PoseSpaceSamples others = without_sample(*in.samples, i);
    auto interp = in.fill(i);
    if (!interp) return Error("puppet choice: sample " + std::to_string(i) + ": " + interp.error());
    IkFill fill;
    fill.interpolator = interp->get();
    fill.controlled = in.samples->controlled;
    fill.keep_roots = true;
    fill.examples = others.keys;
    auto ik = PuppetIk::create(sk, in.diagonal, std::move(fill));
    if (!ik) return Error(ik.error());
    if (Status st = ik->set_free(in.free_joints); !st) return Error(st.error());
    if (Status st = ik->set_residual(in.residual_joints); !st) return Error(st.error());
    if (Status st = ik->set_limits(puppet_sample_limits(sk, others, in.retarget, in.device_joint)); !st)
      return Error(st.error());
    for (size_t c = 0; c < choice.candidates.size(); ++c) {
      IkOptions o = base;
      o.displacement_weight = choice.candidates[c].displacement_weight;
      o.limit_weight = choice.candidates[c].limit_weight;
      o.example_starts = choice.candidates[c].example_starts;
      Pose p = start;
      ik->solve(p, reference, targets, o);
      const double err = puppet_pose_distance(sk, ik->world(), truth, in.diagonal);
      sum[c] += err * err;
    }
  }
  size_t best = 0;
  for (size_t c = 0; c < choice.candidates.size(); ++c) {
    choice.candidates[c].loo_error = std::sqrt(sum[c] / H);
    if (choice.candidates[c].loo_error < choice.candidates[best].loo_error) best = c;
  }
  choice.options.displacement_weight = choice.candidates[best].displacement_weight;
  choice.options.limit_weight = choice.candidates[best].limit_weight;
  choice.options.example_starts = choice.candidates[best].example_starts;
  choice.loo_error = choice.candidates[best].loo_error;
  choice.measured = true;
  choice.held_out = H;
  return choice;
}

}  // namespace tangible
