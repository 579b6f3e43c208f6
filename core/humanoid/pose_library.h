// pose_library: the built-in humanoid poses (made by this project, no third-party motion data), written
// independent of any rest pose (bone directions and twist in a body frame) and retargeted to a character's
// own rest pose. Sample poses for humanoids whose file has no clips.
#pragma once

#include <string_view>
#include <vector>

#include "core/rig/humanoid_map.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

int library_pose_count();
std::string_view library_pose_name(int index);  // "walk-contact-left", "sit", "bow", ...

// Inputs:  skeleton  #J joints; its bind pose is the rest pose the library is retargeted to
//          map       a humanoid map of `skeleton` (is_humanoid(), the 15 required bones present)
// Output:  library_pose_count() sample poses (clip = -1, time = index), each a full #J pose: bones the
//          library does not name (fingers, helpers, control bones) keep their rest (default) transform.
std::vector<SamplePose> library_sample_poses(const Skeleton& skeleton, const HumanoidMap& map);

}  // namespace tangible
