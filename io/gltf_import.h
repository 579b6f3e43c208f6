// import_gltf: reads a rigged glTF 2.0 character (.glb, or .gltf with external or embedded buffers) into
// a core Rig: skeleton with bind and default poses, skinned mesh in world bind space, clips and sample
// poses. See docs/import.md for the conventions (bind pose, deforming joints, duplicate poses).
#pragma once

#include <string>
#include <vector>
#include <numbers>

#include "core/common/result.h"
#include "core/rig/rig.h"

namespace tangible::io {

struct ImportOptions {
  // Two sample poses are duplicates when every joint's local rotation differs by less than this angle
  // (radians) and every local translation by less than this fraction of the bind diagonal.
  double duplicate_rotation = 0.5 * std::numbers::pi / 180.0;
  double duplicate_translation = 1e-3;
  bool load_mesh = true;  // false: skeleton, clips and samples only (faster for the reduction)
};

// Errors name the file and the element, in words a user understands, e.g.
// "Horse.glb: accessors/7: 812 indices reach vertex 900 but the mesh has 640 vertices".
Result<Rig> import_gltf(const std::string& path, const ImportOptions& options = {});

// The same from the bytes of a .glb or self-contained .gltf (external buffer files are refused); `filename`
// is used in messages. For the fuzzer and for data that does not come from a file.
Result<Rig> import_gltf_from_memory(const std::vector<unsigned char>& bytes, const std::string& filename,
                                    const ImportOptions& options = {});

}  // namespace tangible::io
