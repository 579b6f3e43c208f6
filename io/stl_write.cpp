#include "io/stl_write.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace tangible::io {

Status write_stl(const std::string& path, const std::vector<Eigen::Vector3f>& positions,
                 const std::vector<uint32_t>& indices, const std::string& header) {
  if (indices.size() % 3 != 0)
    return Error{path + ": " + std::to_string(indices.size()) + " indices is not a whole number of triangles"};
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= positions.size())
      return Error{path + ": triangle " + std::to_string(i / 3) + ": vertex " + std::to_string(indices[i]) +
                   " out of range (" + std::to_string(positions.size()) + " vertices)"};
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{path + ": cannot open for writing (" + std::strerror(errno) + ")"};
  std::array<char, 80> head{};
  const std::string text = header.rfind("solid", 0) == 0 ? "tangible " + header : header;
  std::memcpy(head.data(), text.data(), std::min(text.size(), head.size()));
  out.write(head.data(), head.size());
  const uint32_t count = static_cast<uint32_t>(indices.size() / 3);
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  for (size_t t = 0; t < indices.size(); t += 3) {
    const Eigen::Vector3f& a = positions[indices[t]];
    const Eigen::Vector3f& b = positions[indices[t + 1]];
    const Eigen::Vector3f& c = positions[indices[t + 2]];
    Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    std::array<float, 12> record{n.x(), n.y(), n.z(), a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z()};
    out.write(reinterpret_cast<const char*>(record.data()), sizeof record);
    const uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), sizeof attribute);
  }
  out.close();
  if (!out) return Error{path + ": write failed (" + std::strerror(errno) + ")"};
  return {};
}

}  // namespace tangible::io
