// GltfBuilder: a glTF 2.0 document under construction, the one form every export takes before the one
// writer (gltf_write.h) turns it into a .glb or .gltf: the JSON and its single binary buffer.
//
// Made either from a rig (build_rig_gltf, gltf_export.h) or from a loaded file (gltf_builder_from_document:
// the original content kept as it is, every buffer merged into one and every image moved into it); takes
// and repairs are then appended with add_view / add_float_accessor / add_integer_accessor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/common/result.h"
#include "io/gltf_document.h"

namespace tangible::io {

inline constexpr int kGltfFloat = 5126, kGltfUnsignedByte = 5121, kGltfUnsignedShort = 5123,
                     kGltfUnsignedInt = 5125;
inline constexpr int kGltfArrayBuffer = 34962, kGltfElementArrayBuffer = 34963;

struct GltfBuilder {
  nlohmann::json doc = nlohmann::json::object();  // the glTF JSON without "buffers" (the writer adds it)
  std::vector<uint8_t> bin;                       // the one buffer every bufferView points into

  // Appends `bytes` bytes as a new bufferView of buffer 0 at a 4-byte aligned offset; `target` is
  // kGltfArrayBuffer, kGltfElementArrayBuffer or 0 (none). Returns the bufferView index.
  int add_view(const void* data, size_t bytes, int target);
  // Float accessor over values.size() / width elements of `width` components (1 SCALAR, 2 VEC2, 3 VEC3,
  // 4 VEC4, 16 MAT4); min and max written when `min_max`. Returns the accessor index.
  int add_float_accessor(const std::vector<float>& values, int width, int target, bool min_max);
  // Integer accessor (component_type kGltfUnsignedByte/Short/Int matching T), not normalized.
  template <class T>
  int add_integer_accessor(const std::vector<T>& values, int width, int component_type, int target) {
    return add_accessor(add_view(values.data(), values.size() * sizeof(T), target), component_type,
                        values.size() / width, width);
  }

 private:
  int add_accessor(int view, int component_type, size_t count, int width);
};

// The original content of a loaded file (load_gltf_document keeps every image's encoded bytes):
// its JSON as read, every buffer merged into the one buffer (bufferViews moved along) and every image
// that had a uri placed in a bufferView of it (mimeType from the file or the bytes). Errors name the file
// and the element, e.g. "Fox.gltf: images/0: its data could not be read (uri fox.png)".
Result<GltfBuilder> gltf_builder_from_document(const GltfDocument& doc);

}  // namespace tangible::io
