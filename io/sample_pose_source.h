// apply_sample_pose_source: where a character's sample poses come from (issue 26, `--poses SOURCE` on
// reduce, curve, interp-eval, pose-eval, record and pipeline):
//   ""          the default: the file's own clips; a file without clips that is a humanoid (Rig::humanoid)
//               takes the built-in humanoid library (core/humanoid/pose_library.h) and says so in one line;
//               a file without clips that is not a humanoid is an error naming --poses FILE and the Pose tab;
//   "library"   the built-in humanoid library (the character must be a humanoid);
//   a path      a glTF file (.glb, .gltf, .vrm) with clips: its sample poses, mapped by joint name when the
//               two skeletons match (every joint of the character has a joint of that name in the other
//               file, with the same parent, bind rotation and offset direction) and through both humanoid
//               maps (core/humanoid/humanoid_retarget.h) otherwise.
// Poses that do not come from the character's own clips have clip = -1 and time = their index.
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/rig/rig.h"

namespace tangible::io {

struct SamplePoseSourceReport {
  // One user-facing line when the poses do not come from the file's own clips, e.g. "dancer_vrm1.vrm has
  // no clips: 40 sample poses from the built-in humanoid library (--poses FILE for another file's clips)";
  // empty otherwise.
  std::string line;
  int poses = 0;  // sample poses the rig has afterwards
};

// Inputs:  rig     an imported character (skeleton, humanoid map, samples from its clips)
//          source  "", "library" or a path, as above
// Output:  rig.samples replaced (or kept, for "" on a file with clips). Errors name the files, e.g.
//          "scorpion.glb has no clips and is not a humanoid: give it sample poses with --poses FILE (a glTF
//          file with clips for the same skeleton) or pose it by hand in the window's Pose tab".
Result<SamplePoseSourceReport> apply_sample_pose_source(Rig& rig, const std::string& source);

}  // namespace tangible::io
