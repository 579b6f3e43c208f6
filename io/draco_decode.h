// decode_draco_mesh: the one translation unit that uses libdraco (like CGAL and CBC in core). It knows
// nothing of glTF: the caller (io/gltf_compression.cpp) says which attributes it wants, by Draco unique id,
// in which component type and with how many components, and gets tightly packed little-endian values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible::io {

// Component types by their glTF codes (5120 byte ... 5126 float).
enum class DracoComponent : int {
  kInt8 = 5120,
  kUint8 = 5121,
  kInt16 = 5122,
  kUint16 = 5123,
  kUint32 = 5125,
  kFloat = 5126,
};

struct DracoAttributeRequest {
  int unique_id = -1;  // the Draco attribute's unique id (glTF: extension "attributes" value)
  DracoComponent component = DracoComponent::kFloat;
  int components = 0;  // per point, 1..4
};

struct DracoDecodedMesh {
  size_t point_count = 0;         // #points (vertices) of the decoded mesh
  std::vector<uint32_t> indices;  // 3 per face, each < point_count
  // One per request, in the same order: point_count * components values of the requested type, packed.
  std::vector<std::vector<unsigned char>> attributes;
};

// Decodes a Draco mesh bitstream. Errors are one line without a file name (the caller adds where), e.g.
// "attribute 3 is missing from the Draco stream" or "Draco: Failed to decode the header.".
Result<DracoDecodedMesh> decode_draco_mesh(const unsigned char* data, size_t size,
                                           const std::vector<DracoAttributeRequest>& requests);

}  // namespace tangible::io
