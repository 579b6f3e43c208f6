// read_accessor: bounds-checked decoding of one glTF accessor into doubles. Every accessor the importer
// reads goes through here: element size and byteStride within the bufferView, bufferView within its
// buffer, sparse indices in range and increasing, float data finite.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "io/gltf_document.h"

namespace tangible::io {

struct AccessorData {
  size_t count = 0;            // #elements
  int components = 0;          // per element: 1 (SCALAR) .. 16 (MAT4, column-major as stored)
  bool integer = false;        // non-normalized integer components (exact values); else float / normalized
  std::vector<double> values;  // count * components, element after element
  double at(size_t element, int component) const { return values[element * components + component]; }
};

// "accessors/<index> (<user>)": the name of an accessor in messages; `user` says what reads it, e.g.
// "meshes/0/primitives/1/attributes/POSITION".
std::string accessor_name(int index, const std::string& user);

// Checks type (TINYGLTF_TYPE_*) and component type (TINYGLTF_COMPONENT_TYPE_*) against the allowed ones
// and, when `normalized_ints` is false, that integer data is not normalized. Errors name the file.
Status check_accessor_format(const GltfDocument& doc, int index, const std::string& user,
                             std::initializer_list<int> types, std::initializer_list<int> component_types);

// What read_accessor does with float components that are not finite: refuse them (the default), or keep
// NaN (skin weights, which gltf_skin_weights.h repairs; infinity is still refused).
enum class NonFinite { kRefuse, kKeepNaN };

// Decodes the accessor (byteStride, matrix column padding, normalized integers, sparse substitution, a
// missing bufferView as zeros). Errors name the file and the accessor.
Result<AccessorData> read_accessor(const GltfDocument& doc, int index, const std::string& user,
                                   NonFinite non_finite = NonFinite::kRefuse);

}  // namespace tangible::io
