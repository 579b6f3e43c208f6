// LivePose: the per-frame live path, device -> character (issue 9):
//   joint angles -> joint rotations R (core/device/joint_angles.h)
//   -> driven bones' local rotations (core/device/retarget.h: q_bone = pre * R * post)
//   -> every other bone from the sample poses (core/pose_space/pose_interpolator.h)
//   -> full Pose (root placement from outside: the device senses only local rotations)
//   -> world matrices -> skinning matrices.
// Built once (allocates); update() allocates nothing and is what the frame loop and the recorder call.
#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/rig/forward_kinematics.h"
#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/rig/pose.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/common/result.h"
#include "core/device/retarget.h"
#include "core/rig/rig.h"

namespace tangible {

class LivePose {
 public:
  // Inputs:  rig    skeleton and sample poses (the interpolator's data)
  //          plan   the device plan made for this rig (parts, samples)
  //          method pose interpolator name (pose_interpolator.h); "" = the measured default
  // Errors:  make_retarget's, pose_space_samples', an unknown method, the interpolator's build errors.
  static Result<LivePose> create(const Rig& rig, const Plan& plan, std::string_view method = "");

  // Inputs:  device_rotations  #parts unit rotations R, PlanSample::device_rotations indexing (splitter
  //                            entries ignored), each in its part's frame
  //          root_placement    applied to every skeleton root, in the frame above the roots
  //                            (root_parent_world): world = root_parent_world * placement * local
  void update(std::span<const Eigen::Quaterniond> device_rotations, const Trs& root_placement = Trs{});
  // The same from per-part model angles (#parts; calibrated, radians).
  void update_from_angles(std::span<const JointAngles> part_angles, const Trs& root_placement = Trs{});

  const Pose& pose() const { return pose_; }                              // #J local transforms
  const Matrix4dVector& world() const { return world_; }                  // #J world matrices
  const Matrix4dVector& skinning() const { return skin_; }                // #J world * inverse(bind world)
  std::span<const Eigen::Quaterniond> driven() const { return driven_; }  // #D, Retarget::bones order
  const Retarget& retarget() const { return retarget_; }
  const std::vector<int>& roots() const { return roots_; }
  int part_count() const { return retarget_.part_count; }
  std::string_view method() const { return interpolator_ ? interpolator_->name() : "rigid"; }
  // The fill for people: for "auto" the configuration chosen and its leave-one-out error.
  std::string fill_description() const {
    return interpolator_ ? describe_pose_interpolator(*interpolator_) : std::string("rigid");
  }
  // The same in plain words, and the method for a tooltip (pose_interpolator_factory.h).
  FillWords fill_words() const {
    return plain_fill_words(interpolator_.get(),
                            retarget_.joint_count - static_cast<int>(retarget_.bones.size()));
  }

 private:
  const Skeleton* skeleton_ = nullptr;  // the rig outlives the LivePose
  Retarget retarget_;
  std::shared_ptr<PoseInterpolator> interpolator_;
  std::vector<int> roots_;
  Pose base_;  // bind pose: translations and scales of every joint
  Matrix4dVector inverse_bind_world_;
  // scratch and outputs, sized once
  std::vector<Eigen::Quaterniond> device_rotations_, driven_, local_;
  Pose pose_;
  Matrix4dVector world_, skin_;
};

}  // namespace tangible
