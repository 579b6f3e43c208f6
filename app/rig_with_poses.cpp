#include "app/rig_with_poses.h"

#include <cstdio>

#include "io/sample_pose_source.h"

namespace tangible::app {

Result<Rig> load_rig_with_poses(const std::string& rig_path, const std::string& poses, const char* command,
                                const io::ImportOptions& options) {
  Result<Rig> rig = io::import_gltf(rig_path, options);
  if (!rig) return rig;
  auto applied = io::apply_sample_pose_source(*rig, poses);
  if (!applied) return Error{applied.error()};
  if (command && !applied->line.empty())
    std::fprintf(stderr, "tangible %s: %s\n", command, applied->line.c_str());
  return rig;
}

}  // namespace tangible::app
