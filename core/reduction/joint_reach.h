// joint_reach: the end stops of a plan's joint parts as the pose fit takes them (pose_fit.h JointReach):
// every joint part of the plan, with its bone and the retargeting contract's pre and post (plan.h), under
// the kit's joint type. reduce() fits the plan's samples with it, so a plan made for a kit with end stops
// (assets/kits/diy.json) has every fitted angle within them.
#pragma once

#include "core/device/plan.h"
#include "core/reduction/pose_fit.h"

namespace tangible {

// Inputs:  plan  its parts (joint parts: joint, pre, post) and plan.kit.joint
// Output:  type = plan.kit.joint; bones, pre, post: one entry per joint part in plan order. For a kit whose
//          joint is unrestricted the lists are empty (the fit is then free, as for the paper's parts).
JointReach joint_reach(const Plan& plan);

}  // namespace tangible
