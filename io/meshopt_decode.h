// decode_meshopt_view: the one translation unit that uses meshoptimizer. It knows nothing of glTF JSON:
// io/gltf_compression.cpp reads an EXT_meshopt_compression bufferView's fields and passes them here.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible::io {

enum class MeshoptMode { kAttributes, kTriangles, kIndices };
enum class MeshoptFilter { kNone, kOctahedral, kQuaternion, kExponential };

struct MeshoptViewLayout {
  MeshoptMode mode = MeshoptMode::kAttributes;
  MeshoptFilter filter = MeshoptFilter::kNone;
  size_t count = 0;   // #elements (vertices, or indices for kTriangles / kIndices)
  size_t stride = 0;  // bytes per element: attributes 1..256 (a multiple of 4), indices 2 or 4
};

// Checks the layout against the extension's rules (stride limits per mode and filter, a triangle count
// that is a multiple of 3); the message names the field, e.g. "byteStride 6 is not a multiple of 4".
Status check_meshopt_layout(const MeshoptViewLayout& layout);

// Decodes `size` compressed bytes into count * stride bytes and applies the filter in place. The layout
// must have passed check_meshopt_layout. Errors are one line without a file name.
Result<std::vector<unsigned char>> decode_meshopt_view(const unsigned char* data, size_t size,
                                                       const MeshoptViewLayout& layout);

}  // namespace tangible::io
