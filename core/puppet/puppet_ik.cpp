#include "core/puppet/puppet_ik.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/rig/transform.h"

namespace tangible {

namespace {

Eigen::Quaterniond puppet_rotation_exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  const Eigen::Vector3d axis = w / a;
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, axis));
}

}  // namespace

Result<PuppetIk> PuppetIk::create(const Skeleton& skeleton, double diagonal, IkFill fill) {
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    return Error("puppet ik: the bind diagonal must be positive");
  const int J = skeleton.joint_count();
  for (int c : fill.controlled)
    if (c < 0 || c >= J) return Error("puppet ik: controlled joint " + std::to_string(c) + " out of range");
  PuppetIk ik;
  ik.skeleton_ = &skeleton;
  ik.diagonal_ = diagonal;
  ik.roots_ = skeleton.roots();
  if (!fill.keep_roots && fill.root_prefix.size() != ik.roots_.size())
    fill.root_prefix.assign(ik.roots_.size(), Eigen::Quaterniond::Identity());
  ik.fill_ = std::move(fill);
  ik.world_.resize(J);
  ik.controlled_.resize(ik.fill_.controlled.size());
  ik.filled_.resize(J);
  ik.perturbed_controlled_.resize(ik.fill_.controlled.size());
  ik.perturbed_filled_.resize(J);
  ik.free_slot_.assign(J, -1);
  ik.controlled_flag_.assign(J, 0);
  for (int c : ik.fill_.controlled) ik.controlled_flag_[c] = 1;
  for (size_t k = 0; k < ik.fill_.examples.size(); ++k)
    if (ik.fill_.examples[k].size() != ik.fill_.controlled.size())
      return Error("puppet ik: example " + std::to_string(k) + " has " +
                   std::to_string(ik.fill_.examples[k].size()) + " rotations for " +
                   std::to_string(ik.fill_.controlled.size()) + " controlled joints");
  // G_j = (1/N) sum over deforming joints i strictly below j of (|y_i|^2 I - y_i y_i^T) / D^2, y_i = i's bind
  // position in j's frame (axes without scale): w^T G_j w is the mean over the N deforming joints of the
  // squared displacement / D^2 that a small turn w of j alone makes (its subtree rigid).
  Matrix4dVector bind_world;
  forward_kinematics(skeleton, bind_pose(skeleton), bind_world);
  std::vector<Eigen::Matrix3d> axes(J);
  for (int j = 0; j < J; ++j) {
    axes[j] = bind_world[j].block<3, 3>(0, 0);
    for (int k = 0; k < 3; ++k)
      if (axes[j].col(k).norm() > 0) axes[j].col(k).normalize();
    axes[j] = axes[j].inverse().eval();
  }
  int deforming = 0;
  for (int i = 0; i < J; ++i) deforming += skeleton.deforming.empty() || skeleton.deforming[i];
  ik.joint_metric_.assign(J, Eigen::Matrix3d::Zero());
  for (int i = 0; i < J; ++i) {
    if (!skeleton.deforming.empty() && !skeleton.deforming[i]) continue;
    for (int j = skeleton.parents[i]; j >= 0; j = skeleton.parents[j]) {
      const Eigen::Vector3d y =
          axes[j] * (bind_world[i].block<3, 1>(0, 3) - bind_world[j].block<3, 1>(0, 3)) / diagonal;
      ik.joint_metric_[j] += y.squaredNorm() * Eigen::Matrix3d::Identity() - y * y.transpose();
    }
  }
  for (Eigen::Matrix3d& g : ik.joint_metric_) g /= std::max(1, deforming);
  return ik;
}

Status PuppetIk::set_free(std::span<const int> free_joints) {
  const int J = skeleton_->joint_count();
  std::vector<int> free(free_joints.begin(), free_joints.end());
  for (size_t i = 0; i < free.size(); ++i) {
    if (free[i] < 0 || free[i] >= J)
      return Error("puppet ik: free joint " + std::to_string(free[i]) + " out of range");
    if (std::find(free.begin(), free.begin() + i, free[i]) != free.begin() + i)
      return Error("puppet ik: free joint " + std::to_string(free[i]) + " repeated");
    if (fill_.interpolator &&
        std::find(fill_.controlled.begin(), fill_.controlled.end(), free[i]) == fill_.controlled.end())
      return Error("puppet ik: free joint " + skeleton_->names[free[i]] + " is not driven by the device");
  }
  free_ = std::move(free);
  const int n = 3 * static_cast<int>(free_.size());
  free_index_.assign(J, -1);
  for (size_t f = 0; f < free_.size(); ++f) free_index_[free_[f]] = static_cast<int>(f);
  // Where each free joint sits among the interpolator's controlled joints (its input to perturb).
  std::fill(free_slot_.begin(), free_slot_.end(), -1);
  for (size_t f = 0; f < free_.size(); ++f) {
    const auto it = std::find(fill_.controlled.begin(), fill_.controlled.end(), free_[f]);
    free_slot_[free_[f]] =
        it == fill_.controlled.end() ? -1 : static_cast<int>(it - fill_.controlled.begin());
  }
  metric_.resize(free_.size());
  if (fill_.interpolator) joint_rates_.resize(3 * J, n);  // without a fill the rates are identities
  normal_.resize(n, n);
  gradient_.resize(n);
  step_.resize(n);
  if (!residual_set_.empty()) return set_residual(std::vector<int>(residual_set_));
  return {};
}

Status PuppetIk::set_residual(std::span<const int> residual_joints) {
  const int J = skeleton_->joint_count();
  std::vector<int> residual;
  for (int r : residual_joints) {
    if (r < 0 || r >= J) return Error("puppet ik: residual joint " + std::to_string(r) + " out of range");
    if (skeleton_->parents[r] < 0)
      return Error("puppet ik: residual joint " + skeleton_->names[r] + " is a root (roots are placed)");
    if (std::find(residual.begin(), residual.end(), r) == residual.end()) residual.push_back(r);
  }
  residual_set_ = std::move(residual);
  if (residual_set_.empty()) {
    residual_ik_.reset();
    return {};
  }
  if (!residual_ik_) {
    auto made = PuppetIk::create(*skeleton_, diagonal_, IkFill{});
    if (!made) return Error(made.error());
    residual_ik_ = std::make_shared<PuppetIk>(std::move(*made));
    residual_ik_->limits_ = limits_;
  }
  stage_free_ = free_;
  for (int r : residual_set_)
    if (std::find(stage_free_.begin(), stage_free_.end(), r) == stage_free_.end()) stage_free_.push_back(r);
  if (stage_free_ != residual_ik_->free_joints()) return residual_ik_->set_free(stage_free_);
  return {};
}

Status PuppetIk::set_limits(PuppetJointLimits limits) {
  const size_t J = static_cast<size_t>(skeleton_->joint_count());
  if (!limits.empty() && (limits.limited.size() != J || limits.low.size() != J || limits.high.size() != J ||
                          limits.bind.size() != J))
    return Error("puppet ik: joint limits for " + std::to_string(limits.limited.size()) +
                 " joints, the skeleton has " + std::to_string(J));
  limits_ = std::move(limits);
  if (residual_ik_) residual_ik_->limits_ = limits_;
  return {};
}

double PuppetIk::limit_term(const Pose& pose, double weight) const {
  if (!(weight > 0) || limits_.empty()) return 0.0;
  double r = 0.0;
  for (int f : free_)
    r += puppet_limit_excess(limits_, f, pose.local[f].rotation).squaredNorm() +
         puppet_stop_excess(limits_, f, pose.local[f].rotation).squaredNorm();
  return weight * r;
}

void PuppetIk::fill(Pose& pose) {
  if (fill_.interpolator) {
    for (size_t c = 0; c < fill_.controlled.size(); ++c)
      controlled_[c] = pose.local[fill_.controlled[c]].rotation;
    fill_.interpolator->query(controlled_, filled_);
    const int J = skeleton_->joint_count();
    for (int j = 0; j < J; ++j)
      if (skeleton_->parents[j] >= 0) pose.local[j].rotation = filled_[j];
    if (!fill_.keep_roots)
      for (size_t k = 0; k < roots_.size(); ++k)
        pose.local[roots_[k]].rotation = (fill_.root_prefix[k] * filled_[roots_[k]]).normalized();
  }
  forward_kinematics(*skeleton_, pose, world_);
}

void PuppetIk::joint_rates(const Pose& pose) {
  joint_rates_.setZero();
  const int F = static_cast<int>(free_.size());
  for (int f = 0; f < F; ++f) joint_rates_.block<3, 3>(3 * free_[f], 3 * f).setIdentity();
  if (!fill_.interpolator) return;
  // The fill's part, by forward differences through the interpolator: each unknown turned by a small
  // angle, the filled joints' local rotations compared (R' = R exp(rate * h)). Controlled joints are the
  // interpolator's inputs: their rates are the identity blocks above.
  constexpr double h = 1e-6;
  const int J = skeleton_->joint_count();
  for (size_t c = 0; c < fill_.controlled.size(); ++c)
    controlled_[c] = pose.local[fill_.controlled[c]].rotation;
  fill_.interpolator->query(controlled_, filled_);
  for (int f = 0; f < F; ++f) {
    const int slot = free_slot_[free_[f]];
    if (slot < 0) continue;
    for (int k = 0; k < 3; ++k) {
      std::copy(controlled_.begin(), controlled_.end(), perturbed_controlled_.begin());
      perturbed_controlled_[slot] =
          (controlled_[slot] * puppet_rotation_exp(h * Eigen::Vector3d::Unit(k))).normalized();
      fill_.interpolator->query(perturbed_controlled_, perturbed_filled_);
      for (int j = 0; j < J; ++j) {
        if (controlled_flag_[j]) continue;
        if (skeleton_->parents[j] < 0 && fill_.keep_roots) continue;  // roots keep the pose's rotation
        joint_rates_.block<3, 1>(3 * j, 3 * f + k) =
            rotation_log(filled_[j].conjugate() * perturbed_filled_[j]) / h;
      }
    }
  }
}

double PuppetIk::target_objective(std::span<const IkTarget> targets, double* max_error) const {
  double e = 0.0, worst = 0.0;
  const double inv_d2 = 1.0 / (diagonal_ * diagonal_);
  for (const IkTarget& t : targets) {
    const double d2 = (world_[t.joint].block<3, 1>(0, 3) - t.position).squaredNorm() * inv_d2;
    e += t.weight * d2;
    worst = std::max(worst, d2);
  }
  if (max_error) *max_error = std::sqrt(worst);
  return e;
}

double PuppetIk::regularisation(const Pose& p, std::span<const Eigen::Quaterniond> reference,
                                double lambda) const {
  double r = 0.0;
  for (size_t f = 0; f < free_.size(); ++f) {
    const Eigen::Vector3d g =
        rotation_log(reference[free_[f]].conjugate() * p.local[free_[f]].rotation);
    r += g.dot(metric_[f] * g);
  }
  return lambda * r;
}

IkResult PuppetIk::solve(Pose& pose, std::span<const Eigen::Quaterniond> reference,
                         std::span<const IkTarget> targets, const IkOptions& options) {
  IkResult result;
  if (!residual_ik_ || targets.empty()) {
    result = solve_filled(pose, reference, targets, options);
  } else {
    // Stage 1: in the pose space (free joints, the fill inside). Stage 2 (when stage 1 leaves a target
    // farther than residual_threshold): free and residual joints, the fill held, regularised toward
    // stage 1's pose. Guard: a full IK of the same joints from the start.
    start_pose_ = pose;
    result = solve_filled(pose, reference, targets, options);
    if (result.max_error > options.residual_threshold) {
      const IkResult filled = result;
      stage_reference_.resize(pose.local.size());
      for (size_t j = 0; j < pose.local.size(); ++j) stage_reference_[j] = pose.local[j].rotation;
      IkOptions stage = options;
      stage.example_starts = 0;
      result = residual_ik_->solve(pose, stage_reference_, targets, stage);
      result.objective_start = filled.objective_start;
      result.iterations += filled.iterations;
      if (options.guard_threshold >= 0 && result.max_error > options.guard_threshold) {
        guard_pose_ = start_pose_;
        IkResult full = residual_ik_->solve(guard_pose_, reference, targets, stage);
        if (full.reach < result.reach) {
          full.objective_start = result.objective_start;
          full.iterations += result.iterations;
          full.full_ik_kept = true;
          result = full;
          std::swap(pose.local, guard_pose_.local);
        } else {
          result.iterations += full.iterations;
        }
      }
    }
    forward_kinematics(*skeleton_, pose, world_);
  }
  result.reach = target_objective(targets, &result.max_error);
  result.reached = result.max_error <= options.reach_tolerance;
  result.unreachable = !result.reached && result.converged;
  result.limited = false;
  if (!limits_.empty()) {
    const auto over = [&](int j) {
      return puppet_limit_violation(limits_, j, pose.local[j].rotation) > 1e-3;
    };
    for (int f : free_) result.limited = result.limited || over(f);
    for (int r : residual_set_) result.limited = result.limited || over(r);
  }
  return result;
}

IkResult PuppetIk::solve_filled(Pose& pose, std::span<const Eigen::Quaterniond> reference,
                                std::span<const IkTarget> targets, const IkOptions& options) {
  for (size_t f = 0; f < free_.size(); ++f)
    metric_[f] = Eigen::Matrix3d::Identity() + options.displacement_weight * joint_metric_[free_[f]];
  IkResult result = descend(pose, reference, targets, options);
  const int starts = options.example_starts;
  if (starts <= 0 || fill_.examples.empty() || free_.empty() || targets.empty() ||
      result.max_error <= options.example_threshold)
    return result;
  const double lambda = options.regularization;
  const int F = static_cast<int>(free_.size());
  free_controlled_.assign(F, -1);
  for (int f = 0; f < F; ++f) {
    const auto it = std::find(fill_.controlled.begin(), fill_.controlled.end(), free_[f]);
    if (it != fill_.controlled.end()) free_controlled_[f] = static_cast<int>(it - fill_.controlled.begin());
  }
  // Where each example stands: E on its filled pose.
  example_order_.clear();
  example_pose_ = pose;
  for (size_t k = 0; k < fill_.examples.size(); ++k) {
    for (int f = 0; f < F; ++f)
      if (free_controlled_[f] >= 0)
        example_pose_.local[free_[f]].rotation = fill_.examples[k][free_controlled_[f]];
    fill(example_pose_);
    const double e = target_objective(targets, nullptr) + regularisation(example_pose_, reference, lambda) +
                     limit_term(example_pose_, options.limit_weight);
    example_order_.emplace_back(e, static_cast<int>(k));
  }
  const int n = std::min<int>(starts, static_cast<int>(example_order_.size()));
  std::partial_sort(example_order_.begin(), example_order_.begin() + n, example_order_.end());
  best_pose_ = pose;
  IkResult best = result;
  for (int i = 0; i < n; ++i) {
    example_pose_ = pose;
    for (int f = 0; f < F; ++f)
      if (free_controlled_[f] >= 0)
        example_pose_.local[free_[f]].rotation =
            fill_.examples[example_order_[i].second][free_controlled_[f]];
    IkResult r = descend(example_pose_, reference, targets, options);
    if (r.objective < best.objective) {
      r.objective_start = result.objective_start;
      r.iterations += best.iterations;
      best = r;
      std::swap(best_pose_.local, example_pose_.local);
    } else {
      best.iterations += r.iterations;
    }
  }
  pose.local = best_pose_.local;
  fill(pose);
  return best;
}

IkResult PuppetIk::descend(Pose& pose, std::span<const Eigen::Quaterniond> reference,
                           std::span<const IkTarget> targets, const IkOptions& options) {
  IkResult result;
  const int F = static_cast<int>(free_.size());
  const int T = static_cast<int>(targets.size());
  const int n = 3 * F;
  const double inv_d = 1.0 / diagonal_;
  const double lambda = options.regularization;
  fill(pose);
  double max_error = 0.0;
  const double wl = limits_.empty() ? 0.0 : options.limit_weight;
  double e =
      target_objective(targets, &max_error) + regularisation(pose, reference, lambda) + limit_term(pose, wl);
  result.objective_start = e;
  result.objective = e;
  result.max_error = max_error;
  if (F == 0 || T == 0 || max_error <= options.stop_error) {
    result.converged = true;
    result.reach = target_objective(targets, nullptr);
    return result;
  }
  jacobian_.resize(3 * T, n);
  residual_.resize(3 * T);
  const bool direct = !fill_.interpolator;
  const bool woodbury = 3 * T < n;
  if (woodbury) {
    blocks_.resize(F);
    jd_.resize(3 * T, n);
    small_.resize(3 * T, 3 * T);
    small_rhs_.resize(3 * T);
  }
  double mu = 1e-3;
  for (int it = 0; it < options.max_iterations; ++it) {
    ++result.iterations;
    // Linearise at the current (filled) pose: how every joint's rotation moves per unknown, then how the
    // targets move with those rotations.
    // The step's acceptance is always judged on the filled pose, so slightly old fill rates only slow the
    // convergence a little; recomputing them costs 3 #F interpolator queries.
    if (!direct && it % std::max(1, options.fill_rate_refresh) == 0) joint_rates(pose);
    jacobian_.setZero();
    for (int t = 0; t < T; ++t) {
      const IkTarget& tg = targets[t];
      const double s = std::sqrt(tg.weight) * inv_d;
      const Eigen::Vector3d p = world_[tg.joint].block<3, 1>(0, 3);
      residual_.segment<3>(3 * t) = s * (p - tg.position);
      // Every joint strictly above the target turns it about that joint's origin (a joint's own rotation
      // does not move its origin).
      for (int j = skeleton_->parents[tg.joint]; j >= 0; j = skeleton_->parents[j]) {
        const int fj = free_index_[j];
        if (direct && fj < 0) continue;
        if (!direct && joint_rates_.middleRows(3 * static_cast<Eigen::Index>(j), 3).isZero(0.0)) continue;
        const Eigen::Matrix4d& w = world_[j];
        const Eigen::Vector3d& scale = pose.local[j].scale;
        Eigen::Matrix3d a = w.block<3, 3>(0, 0);
        for (int k = 0; k < 3; ++k) a.col(k) /= (scale[k] != 0 ? scale[k] : 1.0);
        const Eigen::Vector3d y = a.inverse() * (p - w.block<3, 1>(0, 3));
        const Eigen::Matrix3d turn = -s * a * skew(y);
        if (direct)  // no fill: only the joint's own unknowns turn it (identity rates)
          jacobian_.block<3, 3>(3 * t, 3 * fj) += turn;
        else
          jacobian_.middleRows(3 * t, 3).noalias() +=
              turn.lazyProduct(joint_rates_.middleRows(3 * static_cast<Eigen::Index>(j), 3));
      }
    }
    gradient_.noalias() = jacobian_.transpose() * residual_;
    if (!woodbury) normal_.noalias() = jacobian_.transpose() * jacobian_;
    for (int f = 0; f < F; ++f) {
      const Eigen::Vector3d g =
          rotation_log(reference[free_[f]].conjugate() * pose.local[free_[f]].rotation);
      gradient_.segment<3>(3 * f) += lambda * (metric_[f] * g);
      Eigen::Matrix3d block = lambda * metric_[f];
      if (wl > 0) {
        const Eigen::Quaterniond& q = pose.local[free_[f]].rotation;
        const Eigen::Vector3d x = puppet_limit_excess(limits_, free_[f], q);
        for (int a = 0; a < 3; ++a)
          if (x[a] != 0) {
            gradient_[3 * f + a] += wl * x[a];
            block(a, a) += wl;
          }
        // The kit's stops: d(stop excess)/dw taken as the identity (exact for a turn away from the
        // reachable set along a clamped angle at the stop).
        const Eigen::Vector3d xs = puppet_stop_excess(limits_, free_[f], q);
        if (!xs.isZero(0.0)) {
          gradient_.segment<3>(3 * f) += wl * xs;
          block += wl * Eigen::Matrix3d::Identity();
        }
      }
      if (woodbury)
        blocks_[f] = block;
      else
        normal_.block<3, 3>(3 * f, 3 * f) += block;
    }
    // Damped steps until one descends on the filled pose.
    bool accepted = false;
    while (mu < 1e10) {
      if (woodbury) {
        // (D + J^T J)^-1 = D^-1 - D^-1 J^T (I + J D^-1 J^T)^-1 J D^-1, D block-diagonal (3x3 per joint):
        // O(T^2 F) instead of O(F^3) when the targets are fewer than the unknowns (a full IK).
        for (int f = 0; f < F; ++f) {
          const Eigen::Matrix3d inv = (blocks_[f] + mu * Eigen::Matrix3d::Identity()).inverse();
          step_.segment<3>(3 * f) = -(inv * gradient_.segment<3>(3 * f));
          jd_.middleCols<3>(3 * f).noalias() = jacobian_.middleCols<3>(3 * f) * inv;
        }
        small_.noalias() = jd_ * jacobian_.transpose();
        small_.diagonal().array() += 1.0;
        small_rhs_.noalias() = jacobian_ * step_;
        step_.noalias() -= jd_.transpose() * small_.ldlt().solve(small_rhs_);
      } else {
        for (int i = 0; i < n; ++i) normal_(i, i) += mu;
        step_ = normal_.ldlt().solve(-gradient_);
        for (int i = 0; i < n; ++i) normal_(i, i) -= mu;
      }
      trial_ = pose;
      for (int f = 0; f < F; ++f) {
        Eigen::Quaterniond& q = trial_.local[free_[f]].rotation;
        q = (q * puppet_rotation_exp(step_.segment<3>(3 * f))).normalized();
      }
      fill(trial_);
      double trial_max = 0.0;
      const double e_trial = target_objective(targets, &trial_max) +
                             regularisation(trial_, reference, lambda) + limit_term(trial_, wl);
      if (e_trial < e) {
        const double decrease = e - e_trial;
        std::swap(pose.local, trial_.local);
        e = e_trial;
        max_error = trial_max;
        mu = std::max(mu * 0.3, 1e-9);
        accepted = true;
        if (max_error <= options.stop_error || decrease <= options.relative_tolerance * e)
          result.converged = true;
        break;
      }
      mu *= 10.0;
    }
    if (!accepted) {
      result.converged = true;  // no descent left at any damping: a local minimum
      break;
    }
    if (result.converged) break;
  }
  fill(pose);  // world_ of the returned pose
  result.objective = e;
  result.max_error = max_error;
  result.reach = target_objective(targets, nullptr);
  return result;
}

}  // namespace tangible
