// write_gltf: the one glTF writer. Every export (a rig, a character with its takes) builds a GltfBuilder
// (gltf_builder.h) and hands it here.
//   .glb:  one JSON chunk (compact, space-padded) and one BIN chunk (zero-padded) holding the buffer;
//   .gltf: indented JSON, the buffer in a .bin file beside it (same stem) or, with
//          GltfBufferFile::kEmbedded, in a base64 data: URI so that the file stands alone.
// The bytes depend only on the builder (nlohmann's sorted keys, shortest round-trip numbers). Files are
// written to "<path>.tmp" first and moved into place, so a failed export never leaves half a file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "io/gltf_builder.h"

namespace tangible::io {

enum class GltfBufferFile { kBeside, kEmbedded };

// The .glb bytes of `built`. `name` is used in messages.
Result<std::vector<uint8_t>> gltf_glb_bytes(const GltfBuilder& built, const std::string& name);

// Writes `built` to `path`, the format chosen by the extension (.glb, .vrm or .vrma: binary; .gltf: JSON;
// case-insensitive).
Status write_gltf(const GltfBuilder& built, const std::string& path,
                  GltfBufferFile buffer_file = GltfBufferFile::kBeside);

}  // namespace tangible::io
