// load_gltf_document: the container stage of the importer. Reads a .glb or .gltf file (told apart by
// content), checks what tinygltf 2.7 does not (GLB version and framing, glTF major version, JSON types,
// required extensions, buffer files, node graph), then lets tinygltf build the Model with its buffers.
// Accessor data is not decoded here (see gltf_accessor.h).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "core/common/result.h"
#include "io/gltf_compression.h"

namespace tangible::io {

struct GltfDocument {
  std::string filename;      // base name, used in every message
  nlohmann::json json;       // the JSON as read and checked (what an export passes through)
  tinygltf::Model model;     // buffers loaded and at least as long as their byteLength
  std::vector<int> parent;   // #nodes parent node index, -1 for none (each node has at most one parent)
  GltfCompressionSummary compression;  // what was decoded (io/gltf_compression.h)
  std::vector<int> order;    // #nodes node indices, every parent before its children (depth-first)
};

// Errors read "<file>: <element>: <problem>", e.g.
// "CesiumMan.gltf: requires extension KHR_draco_mesh_compression, which Tangible does not support".
Result<GltfDocument> load_gltf_document(const std::string& path);

// The same from bytes in memory (for the fuzzer); `base_dir` resolves relative buffer URIs ("" = none).
Result<GltfDocument> load_gltf_document_from_memory(const std::vector<unsigned char>& bytes,
                                                    const std::string& filename, const std::string& base_dir);

}  // namespace tangible::io
