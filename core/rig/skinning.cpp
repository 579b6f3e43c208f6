#include "core/rig/skinning.h"

namespace tangible {

void skinning_matrices(const Matrix4dVector& world, const Matrix4dVector& bind_world, Matrix4dVector& skin) {
  skin.resize(world.size());
  for (size_t j = 0; j < world.size(); ++j) skin[j] = world[j] * bind_world[j].inverse();
}

void linear_blend_skinning(const SkinnedMesh& mesh, const Matrix4dVector& skin,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>* normals) {
  linear_blend_skinning(mesh, skin, mesh.positions, normals ? &mesh.normals : nullptr, positions, normals);
}

void linear_blend_skinning(const SkinnedMesh& mesh, const Matrix4dVector& skin,
                           const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& bind_positions,
                           const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>* bind_normals,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>* normals) {
  const int nv = mesh.vertex_count();
  positions.resize(nv, 3);
  if (normals) normals->resize(nv, 3);
  for (int v = 0; v < nv; ++v) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    for (int k = 0; k < kMaxInfluences; ++k) {
      const float w = mesh.weights(v, k);
      if (w != 0.0f) m += static_cast<double>(w) * skin[mesh.joints(v, k)];
    }
    const Eigen::Vector3d p = bind_positions.row(v).transpose().cast<double>();
    positions.row(v) = (m.block<3, 3>(0, 0) * p + m.block<3, 1>(0, 3)).transpose().cast<float>();
    if (normals) {
      // Normals transform by the inverse transpose of the blended linear part.
      const Eigen::Vector3d n = bind_normals->row(v).transpose().cast<double>();
      Eigen::Vector3d out = m.block<3, 3>(0, 0).inverse().transpose() * n;
      const double len = out.norm();
      normals->row(v) = (len > 0 ? out / len : n).transpose().cast<float>();
    }
  }
}

}  // namespace tangible
