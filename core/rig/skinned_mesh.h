// SkinnedMesh: triangles with linear-blend skinning data, in world bind space.
//
// Vertices are stored already placed in the scene at the bind pose (world bind space), so that the
// skinning matrix of joint j in a pose is world(j) * inverse_bind_world(j) (see skinning.h). Rigid meshes
// parented to a joint are stored the same way with weight 1 on that joint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tangible {

inline constexpr int kMaxInfluences = 8;  // two glTF JOINTS_n/WEIGHTS_n sets

struct MeshPart {
  std::string name;             // mesh / material name, for display
  uint32_t first_index = 0;     // into SkinnedMesh::indices
  uint32_t index_count = 0;     // multiple of 3
  Eigen::Vector4f base_color = Eigen::Vector4f(0.8f, 0.8f, 0.8f, 1.0f);  // linear RGBA
};

struct SkinnedMesh {
  // #V rows each.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions;  // world bind space
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> normals;    // unit, world bind space
  Eigen::Matrix<uint16_t, Eigen::Dynamic, kMaxInfluences, Eigen::RowMajor> joints;  // joint indices
  Eigen::Matrix<float, Eigen::Dynamic, kMaxInfluences, Eigen::RowMajor> weights;    // sum to 1; unused = 0
  std::vector<uint32_t> indices;  // triangle list, 3 per triangle, each < #V
  std::vector<MeshPart> parts;

  int vertex_count() const { return static_cast<int>(positions.rows()); }
  int triangle_count() const { return static_cast<int>(indices.size() / 3); }
};

}  // namespace tangible
