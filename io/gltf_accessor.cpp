#include "io/gltf_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace tangible::io {
namespace {

// An accessor without a bufferView is zeros; this caps what a tiny file can make us allocate.
constexpr uint64_t kMaxComponents = uint64_t(1) << 24;

int component_size(int ctype) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// (rows, columns) of an accessor type; (0, 0) if unknown.
void type_shape(int type, int& rows, int& cols) {
  rows = cols = 0;
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      rows = 1, cols = 1;
      break;
    case TINYGLTF_TYPE_VEC2:
      rows = 2, cols = 1;
      break;
    case TINYGLTF_TYPE_VEC3:
      rows = 3, cols = 1;
      break;
    case TINYGLTF_TYPE_VEC4:
      rows = 4, cols = 1;
      break;
    case TINYGLTF_TYPE_MAT2:
      rows = 2, cols = 2;
      break;
    case TINYGLTF_TYPE_MAT3:
      rows = 3, cols = 3;
      break;
    case TINYGLTF_TYPE_MAT4:
      rows = 4, cols = 4;
      break;
    default:
      break;
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "an unknown type";
  }
}

const char* component_name(int ctype) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "byte";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "unsigned byte";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "unsigned int";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "float";
    default:
      return "unknown";
  }
}

double read_component(const unsigned char* p, int ctype) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return static_cast<int8_t>(p[0]);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return 0.0;
  }
}

double normalise_component(double v, int ctype) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return std::max(v / 127.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return v / 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return std::max(v / 32767.0, -1.0);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return v / 65535.0;
    default:
      return v;
  }
}

// Element layout: size in bytes and the byte offset of every component in storage order. Matrix columns
// start on 4-byte boundaries (glTF 2.0, 3.6.2.4).
size_t element_layout(int rows, int cols, int csize, std::vector<size_t>& offsets) {
  offsets.clear();
  if (cols == 1) {
    for (int r = 0; r < rows; ++r) offsets.push_back(size_t(r) * csize);
    return size_t(rows) * csize;
  }
  const size_t col_bytes = (size_t(rows) * csize + 3) / 4 * 4;
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) offsets.push_back(c * col_bytes + size_t(r) * csize);
  return cols * col_bytes;
}

struct Span {
  const unsigned char* data = nullptr;
  size_t stride = 0;
};

// The bytes of `count` elements at `byte_offset` within bufferView `view`, after checking they fit.
Result<Span> view_span(const GltfDocument& doc, int view, uint64_t byte_offset, uint64_t count,
                       size_t elem_size, bool tightly_packed, const std::string& where) {
  const auto& m = doc.model;
  if (view < 0 || view >= static_cast<int>(m.bufferViews.size()))
    return Error{doc.filename + ": " + where + ": bufferView " + std::to_string(view) + " does not exist"};
  const tinygltf::BufferView& bv = m.bufferViews[view];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()))
    return Error{doc.filename + ": bufferViews/" + std::to_string(view) + ": buffer does not exist"};
  const size_t stride = tightly_packed || bv.byteStride == 0 ? elem_size : bv.byteStride;
  if (stride < elem_size)
    return Error{doc.filename + ": " + where + ": byteStride " + std::to_string(stride) + " of bufferViews/" +
                 std::to_string(view) + " is smaller than the element size " + std::to_string(elem_size)};
  const uint64_t needed = count == 0 ? 0 : byte_offset + uint64_t(stride) * (count - 1) + elem_size;
  if (needed > bv.byteLength)
    return Error{doc.filename + ": " + where + ": count x stride exceeds bufferViews/" +
                 std::to_string(view) + " (" + std::to_string(needed) + " > " +
                 std::to_string(bv.byteLength) + " bytes)"};
  const auto& buffer = m.buffers[bv.buffer].data;
  if (uint64_t(bv.byteOffset) + bv.byteLength > buffer.size())
    return Error{doc.filename + ": bufferViews/" + std::to_string(view) + ": runs past the end of buffers/" +
                 std::to_string(bv.buffer)};
  return Span{buffer.data() + bv.byteOffset + byte_offset, stride};
}

}  // namespace

std::string accessor_name(int index, const std::string& user) {
  return "accessors/" + std::to_string(index) + (user.empty() ? "" : " (" + user + ")");
}

Status check_accessor_format(const GltfDocument& doc, int index, const std::string& user,
                             std::initializer_list<int> types, std::initializer_list<int> component_types) {
  const std::string where = doc.filename + ": " + accessor_name(index, user);
  if (index < 0 || index >= static_cast<int>(doc.model.accessors.size()))
    return Error{where + ": does not exist"};
  const tinygltf::Accessor& acc = doc.model.accessors[index];
  if (std::find(types.begin(), types.end(), acc.type) == types.end()) {
    std::string allowed;
    for (int t : types) allowed += (allowed.empty() ? "" : " or ") + std::string(type_name(t));
    return Error{where + ": must be " + allowed + ", not " + type_name(acc.type)};
  }
  if (std::find(component_types.begin(), component_types.end(), acc.componentType) == component_types.end()) {
    std::string allowed;
    for (int c : component_types) allowed += (allowed.empty() ? "" : " or ") + std::string(component_name(c));
    return Error{where + ": components must be " + allowed + ", not " + component_name(acc.componentType)};
  }
  return {};
}

Result<AccessorData> read_accessor(const GltfDocument& doc, int index, const std::string& user,
                                   NonFinite non_finite) {
  const std::string where = accessor_name(index, user);
  const std::string at = doc.filename + ": " + where;
  if (index < 0 || index >= static_cast<int>(doc.model.accessors.size()))
    return Error{at + ": does not exist"};
  const tinygltf::Accessor& acc = doc.model.accessors[index];
  int rows, cols;
  type_shape(acc.type, rows, cols);
  const int csize = component_size(acc.componentType);
  if (rows == 0 || csize == 0) return Error{at + ": unknown type or component type"};
  const bool is_float = acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (acc.normalized && (is_float || acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    return Error{at + ": normalized is true for " + component_name(acc.componentType) +
                 " components, which cannot be normalized"};
  AccessorData out;
  out.count = acc.count;
  out.components = rows * cols;
  out.integer = !is_float && !acc.normalized;
  std::vector<size_t> offsets;
  const size_t elem_size = element_layout(rows, cols, csize, offsets);
  auto decode = [&](const Span& span, size_t count, std::vector<double>& dst) {
    for (size_t e = 0; e < count; ++e) {
      const unsigned char* p = span.data + e * span.stride;
      for (int c = 0; c < out.components; ++c)
        dst[e * out.components + c] = read_component(p + offsets[c], acc.componentType);
    }
  };
  // With a bufferView the file's own bytes bound the size (checked before allocating); without one, the cap.
  Span span;
  if (acc.bufferView >= 0) {
    auto checked = view_span(doc, acc.bufferView, acc.byteOffset, acc.count, elem_size, false, where);
    if (!checked) return Error{checked.error()};
    span = checked.value();
  } else if (uint64_t(acc.count) * out.components > kMaxComponents) {
    return Error{at + ": count " + std::to_string(acc.count) +
                 " is too large for an accessor without bufferView"};
  }
  std::vector<double> raw(acc.count * out.components, 0.0);
  if (acc.bufferView >= 0) decode(span, acc.count, raw);
  if (acc.sparse.isSparse) {
    const auto& sp = acc.sparse;
    if (sp.count < 0 || size_t(sp.count) > acc.count)
      return Error{at + ": sparse count " + std::to_string(sp.count) + " exceeds the accessor count " +
                   std::to_string(acc.count)};
    const int isize = component_size(sp.indices.componentType);
    if (isize == 0 || sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        sp.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)
      return Error{at + ": sparse indices must be unsigned integers"};
    if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
      return Error{at + ": negative sparse byteOffset"};
    auto ispan = view_span(doc, sp.indices.bufferView, sp.indices.byteOffset, sp.count, isize, true,
                           where + "/sparse/indices");
    if (!ispan) return Error{ispan.error()};
    auto vspan = view_span(doc, sp.values.bufferView, sp.values.byteOffset, sp.count, elem_size, true,
                           where + "/sparse/values");
    if (!vspan) return Error{vspan.error()};
    std::vector<double> values(size_t(sp.count) * out.components);
    decode(vspan.value(), sp.count, values);
    double previous = -1.0;
    for (int k = 0; k < sp.count; ++k) {
      const double i = read_component(ispan->data + size_t(k) * isize, sp.indices.componentType);
      if (i >= double(acc.count))
        return Error{at + "/sparse/indices: index " + std::to_string(uint64_t(i)) +
                     " is out of range (count " + std::to_string(acc.count) + ")"};
      if (i <= previous)
        return Error{at + "/sparse/indices: not strictly increasing at element " + std::to_string(k)};
      previous = i;
      std::copy_n(&values[size_t(k) * out.components], out.components, &raw[size_t(i) * out.components]);
    }
  }
  if (is_float) {
    for (size_t k = 0; k < raw.size(); ++k)
      if (!std::isfinite(raw[k]) && !(non_finite == NonFinite::kKeepNaN && std::isnan(raw[k])))
        return Error{at + ": element " + std::to_string(k / out.components) + " is not a finite number (" +
                     (std::isnan(raw[k]) ? "NaN" : "infinity") + ")"};
  } else if (acc.normalized) {
    for (double& v : raw) v = normalise_component(v, acc.componentType);
  }
  out.values = std::move(raw);
  return out;
}

}  // namespace tangible::io
