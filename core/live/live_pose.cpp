#include "core/live/live_pose.h"

#include "core/pose_space/pose_space_samples.h"

namespace tangible {

Result<LivePose> LivePose::create(const Rig& rig, const Plan& plan, std::string_view method) {
  LivePose lp;
  lp.skeleton_ = &rig.skeleton;
  auto rt = make_retarget(plan, rig.skeleton);
  if (!rt.ok()) return Error{rt.error()};
  lp.retarget_ = std::move(rt.value());
  auto samples = pose_space_samples(plan, lp.retarget_, rig.skeleton, rig.samples);
  if (!samples.ok()) return Error{samples.error()};
  const std::string_view name = method.empty() ? default_pose_interpolator() : method;
  std::unique_ptr<PoseInterpolator> interp = make_pose_interpolator(name);
  if (!interp) return Error{"live pose: unknown interpolation method '" + std::string(name) + "'"};
  if (Status s = interp->build(*samples); !s) return Error{s.error()};
  lp.interpolator_ = std::move(interp);

  const int J = rig.skeleton.joint_count();
  lp.roots_ = rig.skeleton.roots();
  lp.base_ = bind_pose(rig.skeleton);
  forward_kinematics(rig.skeleton, lp.base_, lp.inverse_bind_world_);
  for (Eigen::Matrix4d& m : lp.inverse_bind_world_) m = m.inverse().eval();
  lp.device_rotations_.assign(lp.retarget_.part_count, Eigen::Quaterniond::Identity());
  lp.driven_.assign(lp.retarget_.bones.size(), Eigen::Quaterniond::Identity());
  lp.local_.assign(J, Eigen::Quaterniond::Identity());
  lp.pose_ = lp.base_;
  lp.world_.resize(J);
  lp.skin_.resize(J);
  lp.update(lp.device_rotations_);
  return lp;
}

void LivePose::update(std::span<const Eigen::Quaterniond> device_rotations, const Trs& root_placement) {
  retarget_driven(retarget_, device_rotations, driven_);
  interpolator_->query(driven_, local_);
  const int J = static_cast<int>(local_.size());
  for (int j = 0; j < J; ++j) pose_.local[j].rotation = local_[j];
  for (int r : roots_) {
    const Trs& b = base_.local[r];
    pose_.local[r].rotation = (root_placement.rotation * local_[r]).normalized();
    pose_.local[r].translation = root_placement.rotation * b.translation + root_placement.translation;
  }
  forward_kinematics(*skeleton_, pose_, world_);
  for (int j = 0; j < J; ++j) skin_[j].noalias() = world_[j] * inverse_bind_world_[j];
}

void LivePose::update_from_angles(std::span<const JointAngles> part_angles, const Trs& root_placement) {
  const size_t n = std::min(part_angles.size(), device_rotations_.size());
  for (size_t i = 0; i < n; ++i) device_rotations_[i] = joint_rotation(part_angles[i]);
  update(device_rotations_, root_placement);
}

}  // namespace tangible
