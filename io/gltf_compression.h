// decode_gltf_compression: turns a loaded glTF that uses KHR_draco_mesh_compression or
// EXT_meshopt_compression into the plain glTF it stands for, in place, before any accessor is read. Every
// later stage (validation, accessors, mesh, export pass-through) then sees ordinary bufferViews and
// accessors, and the decoded data goes through the same checks as uncompressed data.
//   - EXT_meshopt_compression: every bufferView with the extension is decoded (modes ATTRIBUTES,
//     TRIANGLES, INDICES; filters NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL) from its compressed range into
//     its own range of its (fallback) buffer; fallback buffers (no data in the file) are allocated first.
//   - KHR_draco_mesh_compression: every primitive with the extension is decoded (attributes by their
//     Draco unique ids, indices); its accessors are pointed at the decoded data, appended as one new buffer.
// The extensions are then removed from the model and the JSON (extensionsUsed/Required too), so that a
// pass-through export writes an uncompressed file. io/gltf_document.cpp calls the three functions.
// Used by the container stage only (internal to io/).
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible::io {

// KHR_draco_mesh_compression and EXT_meshopt_compression: required extensions that are decoded here.
bool is_decoded_compression_extension(const std::string& extension);

// A buffer of `doc` ("buffers"/i) that is an EXT_meshopt_compression fallback (its data may be absent).
bool is_meshopt_fallback_buffer(const nlohmann::json& buffer);

// The bytes to give tinygltf, which refuses two things these extensions allow: a buffer that has no data
// (a meshopt fallback) and an indices accessor that has no bufferView (Draco's). `data` (a .glb or .gltf)
// with the JSON's fallback buffers given 4 bytes of a data: URI instead (decode_gltf_compression allocates
// them) and the "indices" of Draco primitives left out (decode_gltf_compression takes them from `doc`).
// Empty when the file has neither (load `data` itself).
std::vector<unsigned char> tinygltf_readable_input(const nlohmann::json& doc, const std::vector<unsigned char>& data,
                                                   bool is_glb);

// What was decoded, for `tangible info` and the import notes.
struct GltfCompressionSummary {
  int draco_primitives = 0;       // primitives decoded from KHR_draco_mesh_compression
  int meshopt_views = 0;          // bufferViews decoded from EXT_meshopt_compression
  uint64_t compressed_bytes = 0;  // bytes of the compressed streams read
  uint64_t decoded_bytes = 0;     // bytes they decoded to
  // One user-facing line per primitive whose accessors did not match its decoded Draco data (the decoded
  // data is used), e.g. "meshes/0/primitives/0 (KHR_draco_mesh_compression): its accessors say 3273
  // vertices, the Draco stream has 3572; the decoded data is used".
  std::vector<std::string> notes;
  bool any() const { return draco_primitives > 0 || meshopt_views > 0; }
};

// Decodes in place (see above); `doc` is the file's JSON (schema-checked), `model` tinygltf's reading of
// it; both are updated. Errors are one line naming the file, the mesh and primitive (or the bufferView's
// first user), e.g. "Dragon.glb: meshes/1/primitives/0/attributes/POSITION: bufferViews/1
// (EXT_meshopt_compression): the meshopt stream is corrupt or truncated (decoder error -2)".
Result<GltfCompressionSummary> decode_gltf_compression(const std::string& file, nlohmann::json& doc,
                                                       tinygltf::Model& model);

}  // namespace tangible::io
