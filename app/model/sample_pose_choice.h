// SamplePoseChoice: where the open character's sample poses come from, as chosen in Inspect ("Sample poses
// from: this file's clips / built-in humanoid poses / another file...", issue 26) and saved in the project
// ("sample_pose_source", io/project_json.h). The poses themselves come from io/sample_pose_source.h, the
// path `--poses SOURCE` takes on the commands, so the window and the commands give the same poses.
//
// No ImGui, GLFW or GL here (app/model/ is tested without a display).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/rig/rig.h"

namespace tangible::app {

enum class SamplePoseKind { kClips, kLibrary, kFile };

const char* sample_pose_kind_name(SamplePoseKind kind);  // "clips", "library", "file" (the project's words)
std::optional<SamplePoseKind> sample_pose_kind_from_name(const std::string& name);

struct SamplePoseChoice {
  SamplePoseKind kind = SamplePoseKind::kClips;
  std::string path;  // kFile: the glTF (.glb, .gltf, .vrm) whose clips give the poses; "" otherwise
  bool operator==(const SamplePoseChoice&) const = default;
};

// What a character gets when nothing was chosen: its clips; the library for a humanoid without clips (as the
// commands do without --poses).
SamplePoseChoice default_sample_pose_choice(const Rig& rig);

// Inputs:  rig          the character; rig.samples is replaced
//          own_samples  the sample poses of the character's own clips (as imported)
//          choice       where the poses come from
// Output:  the one line Inspect shows, saying how many poses come from where ("65 sample poses from the
//          built-in humanoid library"); on an error (not a humanoid, a file without clips or whose skeleton
//          does not map) rig.samples is left as it was and the message names the files.
Result<std::string> apply_sample_pose_choice(Rig& rig, const std::vector<SamplePose>& own_samples,
                                             const SamplePoseChoice& choice);

// The line for a character without clips whose poses would come from its (absent) clips: for a
// non-humanoid, how to give it poses.
inline constexpr const char* kNoClipsHint =
    "no clips: pose it by hand in the Pose tab and Add as sample pose, or take poses from another file";

}  // namespace tangible::app
