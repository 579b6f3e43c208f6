#include "core/puppet/puppet_session.h"

#include <algorithm>
#include <cmath>

#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_choice.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/rig/transform.h"

namespace tangible {

namespace {

// Rotation part of a 3x3 linear map (polar decomposition for scaled frames).
Eigen::Quaterniond puppet_frame_rotation(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d r = m;
  for (int k = 0; k < 3; ++k) {
    const double n = r.col(k).norm();
    if (n > 0) r.col(k) /= n;
  }
  return Eigen::Quaterniond(r).normalized();
}

bool same_snapshot(const PuppetSnapshot& a, const PuppetSnapshot& b) {
  if (a.pins.size() != b.pins.size() || a.pose.local.size() != b.pose.local.size()) return false;
  for (size_t i = 0; i < a.pins.size(); ++i)
    if (a.pins[i].effector != b.pins[i].effector || a.pins[i].position != b.pins[i].position) return false;
  if (a.placement.translation != b.placement.translation ||
      a.placement.rotation.coeffs() != b.placement.rotation.coeffs())
    return false;
  for (size_t j = 0; j < a.pose.local.size(); ++j)
    if (a.pose.local[j].rotation.coeffs() != b.pose.local[j].rotation.coeffs() ||
        a.pose.local[j].translation != b.pose.local[j].translation)
      return false;
  return true;
}

}  // namespace

Result<PuppetSession> PuppetSession::create(const Rig& rig, const Plan& plan, std::string_view method,
                                            std::shared_ptr<PoseInterpolator> interpolator, bool choose) {
  PuppetSession s;
  s.rig_ = &rig;
  auto rt = make_retarget(plan, rig.skeleton);
  if (!rt) return Error("puppet: " + rt.error());
  s.retarget_ = std::move(*rt);
  if (s.retarget_.bones.empty()) return Error("puppet: the plan has no joint parts");
  std::vector<int> rig_sample;
  auto samples = pose_space_samples(plan, s.retarget_, rig.skeleton, rig.samples, &rig_sample);
  if (!interpolator) {
    if (!samples) return Error("puppet: " + samples.error());
    const std::string_view name = method.empty() ? default_pose_interpolator() : method;
    std::unique_ptr<PoseInterpolator> made = make_pose_interpolator(name);
    if (!made) return Error("puppet: unknown interpolation method '" + std::string(name) + "'");
    if (Status st = made->build(*samples); !st) return Error("puppet: " + st.error());
    interpolator = std::move(made);
  }
  s.interpolator_ = std::move(interpolator);
  s.effectors_ = puppet_effectors(plan, rig.skeleton);
  s.roots_ = rig.skeleton.roots();
  s.bind_ = bind_pose(rig.skeleton);
  s.diagonal_ = bind_diagonal(rig.skeleton);
  if (!(s.diagonal_ > 0)) s.diagonal_ = 1.0;
  IkFill fill;
  fill.interpolator = s.interpolator_.get();
  fill.controlled = s.retarget_.bones;
  fill.keep_roots = false;
  fill.root_prefix.assign(s.roots_.size(), Eigen::Quaterniond::Identity());
  // The example starts of a reach the warm start cannot make (IkOptions::example_threshold): the pose
  // space's sample keys (none when the samples cannot be made for an interpolator given from outside).
  if (samples) fill.examples = samples->keys;
  auto ik = PuppetIk::create(rig.skeleton, s.diagonal_, std::move(fill));
  if (!ik) return Error(ik.error());
  s.ik_.emplace(std::move(*ik));
  {
    // The samples' ranges and the kit's end stops of the device joints (puppet_limits.h).
    PuppetJointLimits limits;
    if (samples) limits = puppet_sample_limits(rig.skeleton, *samples);
    puppet_add_device_stops(limits, rig.skeleton, s.retarget_, plan.kit.joint);
    if (Status st = s.ik_->set_limits(std::move(limits)); !st) return Error("puppet: " + st.error());
  }
  if (samples && choose) {
    // The per-character choice (puppet_choice.h) over the sample poses, as the puppet solves: every
    // effector a target, the driven bones free, every bone above the effectors residual.
    std::vector<Pose> poses;
    for (int i : rig_sample) poses.push_back(rig.samples[i].pose);
    std::vector<int> device_free, effector_joints;
    for (int b : s.retarget_.bones)
      if (rig.skeleton.parents[b] >= 0) device_free.push_back(b);
    for (const PuppetEffector& e : s.effectors_) effector_joints.push_back(e.joint);
    PuppetChoiceInputs in;
    in.skeleton = &rig.skeleton;
    in.diagonal = s.diagonal_;
    in.samples = &*samples;
    in.poses = poses;
    in.free_joints = device_free;
    in.residual_joints = puppet_bones_above(rig.skeleton, effector_joints);
    in.effectors = effector_joints;
    in.retarget = &s.retarget_;
    in.device_joint = plan.kit.joint;
    const std::string fill_method(s.interpolator_->name());
    const PoseSpaceChoice* chosen = pose_space_choice_of(*s.interpolator_);
    const PoseSpaceSamples data = chosen ? chosen->data : *samples;
    const std::string inner = chosen ? chosen->method : fill_method;
    in.fill = [data, inner](int i) -> Result<std::unique_ptr<PoseInterpolator>> {
      std::unique_ptr<PoseInterpolator> made = make_pose_interpolator(inner);
      if (!made) return Error("unknown interpolator " + inner);
      if (Status st = made->build(without_sample(data, i)); !st) return Error(st.error());
      return made;
    };
    IkOptions base{
        .max_iterations = 50, .regularization = 1e-4, .stop_error = 1e-6, .relative_tolerance = 1e-10};
    auto c = choose_puppet_solver(in, base);
    if (!c) return Error("puppet: " + c.error());
    s.choice_ = std::move(*c);
    if (s.choice_.measured) {
      s.options.ik.displacement_weight = s.choice_.options.displacement_weight;
      // The puppet stays inside the limits even where the choice weighs them 0 (held-out poses beyond the
      // other samples' range: pose-eval's reach to them is better without): at least weight 1.
      s.options.ik.limit_weight = std::max(1.0, s.choice_.options.limit_weight);
      s.options.ik.example_starts = s.choice_.options.example_starts;
    }
  }
  s.pose_ = s.bind_;
  s.reference_.resize(rig.skeleton.joint_count());
  s.refill();
  return s;
}

void PuppetSession::place_roots() {
  // The fill composes the root rotations with the placement (set_root_prefix); translations are set here.
  for (int r : roots_)
    pose_.local[r].translation = placement_.rotation * bind_.local[r].translation + placement_.translation;
}

void PuppetSession::refill() {
  place_roots();
  ik_->fill(pose_);
  world_ = ik_->world();
}

void PuppetSession::set_free_for(int reach_effector, int keep_driven) {
  free_scratch_.clear();
  const auto add_chain = [&](int e) {
    for (int b : effectors_[e].chain_bones)  // roots are placed (set_placement), never solved
      if (rig_->skeleton.parents[b] >= 0 &&
          std::find(free_scratch_.begin(), free_scratch_.end(), b) == free_scratch_.end())
        free_scratch_.push_back(b);
  };
  if (reach_effector >= 0) add_chain(reach_effector);
  for (const PuppetPin& p : pins_)
    if (p.effector != reach_effector) add_chain(p.effector);
  if (keep_driven >= 0) {
    const int bone = retarget_.bones[keep_driven];
    free_scratch_.erase(std::remove(free_scratch_.begin(), free_scratch_.end(), bone), free_scratch_.end());
  }
  if (free_scratch_ != ik_->free_joints()) (void)ik_->set_free(free_scratch_);
  // Residual freedom: every bone above the edit's targets (the fill held; PuppetIk's residual stage).
  target_joints_.clear();
  if (reach_effector >= 0) target_joints_.push_back(effectors_[reach_effector].joint);
  for (const PuppetPin& p : pins_) target_joints_.push_back(effectors_[p.effector].joint);
  residual_scratch_ = puppet_bones_above(rig_->skeleton, target_joints_);
  if (keep_driven >= 0) {
    const int bone = retarget_.bones[keep_driven];
    residual_scratch_.erase(std::remove(residual_scratch_.begin(), residual_scratch_.end(), bone),
                            residual_scratch_.end());
  }
  if (residual_scratch_ != ik_->residual_joints()) (void)ik_->set_residual(residual_scratch_);
}

bool PuppetSession::limit_reached(int e) const {
  if (e < 0 || e >= static_cast<int>(effectors_.size()) || ik_->limits().empty()) return false;
  const Skeleton& sk = rig_->skeleton;
  for (int j = sk.parents[effectors_[e].joint]; j >= 0; j = sk.parents[j])
    if (puppet_limit_excess(ik_->limits(), j, pose_.local[j].rotation).lpNorm<Eigen::Infinity>() > 1e-3)
      return true;
  return false;
}

IkResult PuppetSession::reach(int e, const Eigen::Vector3d& target) {
  if (e < 0 || e >= static_cast<int>(effectors_.size())) return {};
  set_free_for(e, -1);
  targets_.clear();
  targets_.push_back({effectors_[e].joint, target, 1.0});
  for (const PuppetPin& p : pins_)
    if (p.effector != e) targets_.push_back({effectors_[p.effector].joint, p.position, options.pin_weight});
  for (size_t j = 0; j < pose_.local.size(); ++j) reference_[j] = pose_.local[j].rotation;
  place_roots();
  const IkResult r = ik_->solve(pose_, reference_, targets_, options.ik);
  world_ = ik_->world();
  return r;
}

IkResult PuppetSession::hold_pins(int keep_driven) {
  if (pins_.empty()) return {};
  set_free_for(-1, keep_driven);
  targets_.clear();
  for (const PuppetPin& p : pins_)
    targets_.push_back({effectors_[p.effector].joint, p.position, options.pin_weight});
  for (size_t j = 0; j < pose_.local.size(); ++j) reference_[j] = pose_.local[j].rotation;
  place_roots();
  const IkResult r = ik_->solve(pose_, reference_, targets_, options.ik);
  world_ = ik_->world();
  return r;
}

void PuppetSession::rotate_driven(int d, const Eigen::Quaterniond& world_rotation) {
  if (d < 0 || d >= static_cast<int>(retarget_.bones.size())) return;
  const int bone = retarget_.bones[d];
  const int parent = rig_->skeleton.parents[bone];
  // The frame the bone's local rotation lives in, in world axes.
  Eigen::Matrix3d above = parent >= 0
                              ? Eigen::Matrix3d(world_[parent].block<3, 3>(0, 0))
                              : Eigen::Matrix3d(rig_->skeleton.root_parent_world[bone].block<3, 3>(0, 0));
  const Eigen::Quaterniond p = puppet_frame_rotation(above);
  Eigen::Quaterniond& q = pose_.local[bone].rotation;
  q = ((p.conjugate() * world_rotation * p) * q).normalized();
  refill();
  hold_pins(d);
}

void PuppetSession::set_placement(const Trs& placement) {
  placement_ = placement;
  placement_.rotation.normalize();
  ik_->set_root_prefix(placement_.rotation);
  refill();
  hold_pins();
}

void PuppetSession::set_pinned(int e, bool on) {
  if (e < 0 || e >= static_cast<int>(effectors_.size())) return;
  pins_.erase(std::remove_if(pins_.begin(), pins_.end(), [&](const PuppetPin& p) { return p.effector == e; }),
              pins_.end());
  if (on) pins_.push_back({e, effector_position(e)});
}

bool PuppetSession::pinned(int e) const {
  return std::any_of(pins_.begin(), pins_.end(), [&](const PuppetPin& p) { return p.effector == e; });
}

double PuppetSession::pin_error() const {
  double worst = 0.0;
  for (const PuppetPin& p : pins_)
    worst = std::max(worst, (effector_position(p.effector) - p.position).norm());
  return worst / diagonal_;
}

void PuppetSession::set_key_pose(std::span<const Eigen::Quaterniond> rotations,
                                 std::span<const Eigen::Vector3d> roots) {
  for (size_t j = 0; j < rotations.size() && j < pose_.local.size(); ++j)
    pose_.local[j].rotation = rotations[j].normalized();
  if (!roots_.empty() && !roots.empty()) {
    const int r0 = roots_[0];
    placement_.rotation = (pose_.local[r0].rotation * bind_.local[r0].rotation.conjugate()).normalized();
    placement_.translation = roots[0] - placement_.rotation * bind_.local[r0].translation;
  }
  ik_->set_root_prefix(placement_.rotation);
  // Shown as recorded (no re-fill): between keys this is exactly what the exported animation plays.
  forward_kinematics(rig_->skeleton, pose_, world_);
}

TakeKey PuppetSession::key(double time) const {
  TakeKey k;
  k.time = time;
  k.rotations.reserve(pose_.local.size());
  for (const Trs& t : pose_.local) k.rotations.push_back(t.rotation);
  for (int r : roots_) k.root_translations.push_back(pose_.local[r].translation);
  return k;
}

void PuppetSession::reset() {
  pins_.clear();
  for (size_t j = 0; j < pose_.local.size(); ++j) pose_.local[j].rotation = bind_.local[j].rotation;
  refill();
}

void PuppetSession::begin_edit() { edit_start_ = snapshot(); }

bool PuppetSession::end_edit() {
  if (!edit_start_) return false;
  const bool changed = !same_snapshot(*edit_start_, snapshot());
  if (changed) {
    undo_.push_back(std::move(*edit_start_));
    if (undo_.size() > options.history_limit) undo_.erase(undo_.begin());
    redo_.clear();
  }
  edit_start_.reset();
  return changed;
}

void PuppetSession::restore(const PuppetSnapshot& s) {
  pose_ = s.pose;
  placement_ = s.placement;
  pins_ = s.pins;
  ik_->set_root_prefix(placement_.rotation);
  // The snapshot is already filled: only the world matrices are recomputed (no re-fill, so exact).
  forward_kinematics(rig_->skeleton, pose_, world_);
}

bool PuppetSession::undo() {
  if (undo_.empty()) return false;
  redo_.push_back(snapshot());
  restore(undo_.back());
  undo_.pop_back();
  return true;
}

bool PuppetSession::redo() {
  if (redo_.empty()) return false;
  undo_.push_back(snapshot());
  restore(redo_.back());
  redo_.pop_back();
  return true;
}

}  // namespace tangible
