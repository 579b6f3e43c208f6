#include "io/draco_decode.h"

#include <draco/compression/decode.h>

#include <cstring>
#include <memory>

namespace tangible::io {
namespace {

// Points of one attribute converted to T (normalized integers become floats in [-1, 1] / [0, 1] when T
// is float; missing components are 0), packed after each other.
template <class T>
bool convert_draco_points(const draco::PointAttribute& attr, size_t points, int components,
                          std::vector<unsigned char>& out) {
  out.resize(points * components * sizeof(T));
  T value[4];
  for (size_t p = 0; p < points; ++p) {
    const draco::AttributeValueIndex avi = attr.mapped_index(draco::PointIndex(static_cast<uint32_t>(p)));
    if (avi.value() >= attr.size()) return false;
    if (!attr.ConvertValue<T>(avi, static_cast<int8_t>(components), value)) return false;
    std::memcpy(out.data() + p * components * sizeof(T), value, components * sizeof(T));
  }
  return true;
}

bool convert_draco_attribute(const draco::PointAttribute& attr, size_t points, const DracoAttributeRequest& r,
                             std::vector<unsigned char>& out) {
  switch (r.component) {
    case DracoComponent::kInt8:
      return convert_draco_points<int8_t>(attr, points, r.components, out);
    case DracoComponent::kUint8:
      return convert_draco_points<uint8_t>(attr, points, r.components, out);
    case DracoComponent::kInt16:
      return convert_draco_points<int16_t>(attr, points, r.components, out);
    case DracoComponent::kUint16:
      return convert_draco_points<uint16_t>(attr, points, r.components, out);
    case DracoComponent::kUint32:
      return convert_draco_points<uint32_t>(attr, points, r.components, out);
    case DracoComponent::kFloat:
      return convert_draco_points<float>(attr, points, r.components, out);
  }
  return false;
}

}  // namespace

Result<DracoDecodedMesh> decode_draco_mesh(const unsigned char* data, size_t size,
                                           const std::vector<DracoAttributeRequest>& requests) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  auto geometry = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!geometry.ok()) return Error{"Draco: " + geometry.status().error_msg_string()};
  if (geometry.value() != draco::TRIANGULAR_MESH) return Error{"the Draco stream is not a triangle mesh"};
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return Error{"Draco: " + decoded.status().error_msg_string()};
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (!mesh) return Error{"Draco: no mesh decoded"};

  DracoDecodedMesh out;
  out.point_count = mesh->num_points();
  out.indices.resize(size_t(mesh->num_faces()) * 3);
  for (uint32_t f = 0; f < mesh->num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = face[k].value();
      if (i >= out.point_count)
        return Error{"Draco face " + std::to_string(f) + " refers to point " + std::to_string(i) + " of " +
                     std::to_string(out.point_count)};
      out.indices[size_t(f) * 3 + k] = i;
    }
  }
  for (const DracoAttributeRequest& r : requests) {
    if (r.components < 1 || r.components > 4)
      return Error{"Draco attribute " + std::to_string(r.unique_id) + ": " + std::to_string(r.components) +
                   " components requested (1 to 4 supported)"};
    const draco::PointAttribute* attr =
        r.unique_id < 0 ? nullptr : mesh->GetAttributeByUniqueId(uint32_t(r.unique_id));
    if (!attr) return Error{"attribute " + std::to_string(r.unique_id) + " is missing from the Draco stream"};
    if (attr->num_components() != r.components)
      return Error{"Draco attribute " + std::to_string(r.unique_id) + " has " +
                   std::to_string(int(attr->num_components())) + " components but its accessor has " +
                   std::to_string(r.components)};
    out.attributes.emplace_back();
    if (!convert_draco_attribute(*attr, out.point_count, r, out.attributes.back()))
      return Error{"Draco attribute " + std::to_string(r.unique_id) +
                   " cannot be converted to its accessor's type"};
  }
  return out;
}

}  // namespace tangible::io
