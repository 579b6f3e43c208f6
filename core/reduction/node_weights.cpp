#include "core/reduction/node_weights.h"

#include <Eigen/Geometry>

namespace tangible {

std::vector<double> node_weights(const Skeleton& skeleton, const SkinnedMesh& mesh, bool* used_fallback) {
  const int n = skeleton.joint_count();
  std::vector<double> w(n, 0.0);
  const int nv = mesh.vertex_count();
  std::vector<double> vertex_area(nv, 0.0);
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
    if (a >= static_cast<uint32_t>(nv) || b >= static_cast<uint32_t>(nv) || c >= static_cast<uint32_t>(nv)) continue;
    const Eigen::Vector3d pa = mesh.positions.row(a).cast<double>().transpose();
    const Eigen::Vector3d pb = mesh.positions.row(b).cast<double>().transpose();
    const Eigen::Vector3d pc = mesh.positions.row(c).cast<double>().transpose();
    const double third = (pb - pa).cross(pc - pa).norm() / 6.0;
    vertex_area[a] += third;
    vertex_area[b] += third;
    vertex_area[c] += third;
  }
  const bool has_skin = mesh.joints.rows() == nv && mesh.weights.rows() == nv;
  if (has_skin) {
    for (int v = 0; v < nv; ++v) {
      for (int k = 0; k < kMaxInfluences; ++k) {
        const double s = mesh.weights(v, k);
        const int j = mesh.joints(v, k);
        if (s > 0.0 && j < n && skeleton.deforming[j]) w[j] += vertex_area[v] * s;
      }
    }
  }
  double total = 0.0;
  for (double x : w) total += x;
  const bool fallback = !(total > 0.0);
  if (fallback)
    for (int j = 0; j < n; ++j) w[j] = skeleton.deforming[j] ? 1.0 : 0.0;
  if (used_fallback) *used_fallback = fallback;
  return w;
}

}  // namespace tangible
