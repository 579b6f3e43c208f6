// load_rig_with_poses: a character imported and given its sample poses from `--poses SOURCE`
// (io/sample_pose_source.h: "" = the file's clips, or the humanoid library for a clip-less humanoid;
// "library"; or another glTF file). When the poses do not come from the file's own clips it prints the one
// line saying where they come from on stderr, prefixed "tangible <command>: " (command = nullptr: silent).
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/rig/rig.h"
#include "io/gltf_import.h"

namespace tangible::app {

Result<Rig> load_rig_with_poses(const std::string& rig_path, const std::string& poses, const char* command,
                                const io::ImportOptions& options = {});

// The help text of the --poses option, the same on every command.
inline constexpr const char* kPosesOptionHelp =
    "Sample poses from: 'library' (built-in humanoid poses) or a glTF file with clips (default: the "
    "file's clips; the library for a humanoid without clips)";

}  // namespace tangible::app
