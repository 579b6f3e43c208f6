#include "io/meshopt_decode.h"

#include <meshoptimizer.h>

namespace tangible::io {

Status check_meshopt_layout(const MeshoptViewLayout& l) {
  const std::string stride = "byteStride " + std::to_string(l.stride);
  if (l.mode == MeshoptMode::kAttributes) {
    if (l.stride == 0 || l.stride > 256) return Error{stride + " is outside 1..256 for mode ATTRIBUTES"};
    if (l.stride % 4 != 0) return Error{stride + " is not a multiple of 4 (mode ATTRIBUTES)"};
    if (l.filter == MeshoptFilter::kOctahedral && l.stride != 4 && l.stride != 8)
      return Error{stride + " must be 4 or 8 for filter OCTAHEDRAL"};
    if (l.filter == MeshoptFilter::kQuaternion && l.stride != 8)
      return Error{stride + " must be 8 for filter QUATERNION"};
    return {};
  }
  if (l.filter != MeshoptFilter::kNone) return Error{"a filter is only allowed with mode ATTRIBUTES"};
  if (l.stride != 2 && l.stride != 4) return Error{stride + " must be 2 or 4 for index data"};
  if (l.mode == MeshoptMode::kTriangles && l.count % 3 != 0)
    return Error{"count " + std::to_string(l.count) + " is not a multiple of 3 (mode TRIANGLES)"};
  return {};
}

Result<std::vector<unsigned char>> decode_meshopt_view(const unsigned char* data, size_t size,
                                                       const MeshoptViewLayout& l) {
  if (Status st = check_meshopt_layout(l); !st) return Error{st.error()};
  std::vector<unsigned char> out(l.count * l.stride);
  int rc = 0;
  switch (l.mode) {
    case MeshoptMode::kAttributes:
      rc = meshopt_decodeVertexBuffer(out.data(), l.count, l.stride, data, size);
      break;
    case MeshoptMode::kTriangles:
      rc = meshopt_decodeIndexBuffer(out.data(), l.count, l.stride, data, size);
      break;
    case MeshoptMode::kIndices:
      rc = meshopt_decodeIndexSequence(out.data(), l.count, l.stride, data, size);
      break;
  }
  if (rc != 0)
    return Error{"the meshopt stream is corrupt or truncated (decoder error " + std::to_string(rc) + ")"};
  switch (l.filter) {
    case MeshoptFilter::kNone:
      break;
    case MeshoptFilter::kOctahedral:
      meshopt_decodeFilterOct(out.data(), l.count, l.stride);
      break;
    case MeshoptFilter::kQuaternion:
      meshopt_decodeFilterQuat(out.data(), l.count, l.stride);
      break;
    case MeshoptFilter::kExponential:
      meshopt_decodeFilterExp(out.data(), l.count, l.stride);
      break;
  }
  return out;
}

}  // namespace tangible::io
