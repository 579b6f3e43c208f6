#include "mesh_decimation.h"

#include <algorithm>
#include <queue>
#include <tuple>

namespace tangible::gen {
namespace {

struct Candidate {
  double cost;
  int from, to;              // move `from` onto `to`
  int from_stamp, to_stamp;  // vertex versions when pushed (stale entries are skipped)
  bool operator>(const Candidate& o) const { return std::tie(cost, from, to) > std::tie(o.cost, o.from, o.to); }
};

}  // namespace

void decimate(WeightedMesh& m, int max_triangles) {
  const int nv = static_cast<int>(m.positions.size());
  const int nt = static_cast<int>(m.triangles.size());
  if (nt <= max_triangles) return;

  // Plane quadrics, area weighted.
  std::vector<Eigen::Matrix4d> quadric(nv, Eigen::Matrix4d::Zero());
  std::vector<std::vector<int>> vertex_triangles(nv);
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3i& f = m.triangles[t];
    const Eigen::Vector3d n = (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
    const double area2 = n.norm();
    for (int k = 0; k < 3; ++k) vertex_triangles[f[k]].push_back(t);
    if (area2 <= 0) continue;
    const Eigen::Vector3d u = n / area2;
    const Eigen::Vector4d plane(u.x(), u.y(), u.z(), -u.dot(m.positions[f[0]]));
    const Eigen::Matrix4d k = 0.5 * area2 * plane * plane.transpose();
    for (int c = 0; c < 3; ++c) quadric[f[c]] += k;
  }
  std::vector<uint8_t> alive_triangle(nt, 1), alive_vertex(nv, 1);
  std::vector<int> stamp(nv, 0);
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> queue;

  auto neighbours = [&](int v) {
    std::vector<int> out;
    for (int t : vertex_triangles[v])
      for (int k = 0; k < 3; ++k)
        if (m.triangles[t][k] != v) out.push_back(m.triangles[t][k]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  auto push = [&](int from, int to) {
    const Eigen::Vector4d p = m.positions[to].homogeneous();
    const double cost = p.dot((quadric[from] + quadric[to]) * p);
    queue.push({cost, from, to, stamp[from], stamp[to]});
  };
  auto on_seam = [&](int v) {
    for (int t : vertex_triangles[v])
      if (m.triangle_part[t] != m.triangle_part[vertex_triangles[v][0]]) return true;
    return false;
  };
  auto normal = [&](const Eigen::Vector3i& f) {
    return Eigen::Vector3d((m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]));
  };

  for (int v = 0; v < nv; ++v)
    for (int n : neighbours(v)) push(v, n);

  int triangles = nt;
  while (triangles > max_triangles && !queue.empty()) {
    const Candidate c = queue.top();
    queue.pop();
    const int from = c.from, to = c.to;
    if (!alive_vertex[from] || !alive_vertex[to] || c.from_stamp != stamp[from] || c.to_stamp != stamp[to]) continue;
    // Triangles on the edge, and the link condition (exactly two, sharing exactly two neighbours).
    std::vector<int> shared, moved;
    for (int t : vertex_triangles[from]) {
      const Eigen::Vector3i& f = m.triangles[t];
      (f[0] == to || f[1] == to || f[2] == to ? shared : moved).push_back(t);
    }
    if (shared.size() != 2) continue;
    const std::vector<int> nf = neighbours(from), nt_ = neighbours(to);
    if (nf.size() <= 3 || nt_.size() <= 3) continue;
    std::vector<int> common;
    std::set_intersection(nf.begin(), nf.end(), nt_.begin(), nt_.end(), std::back_inserter(common));
    if (common.size() != 2) continue;
    // Keep material seams: a seam vertex only slides along the seam.
    if (on_seam(from) && m.triangle_part[shared[0]] == m.triangle_part[shared[1]]) continue;
    // No flipped or squashed triangles.
    bool ok = true;
    for (int t : moved) {
      Eigen::Vector3i f = m.triangles[t];
      const Eigen::Vector3d before = normal(f);
      for (int k = 0; k < 3; ++k)
        if (f[k] == from) f[k] = to;
      const Eigen::Vector3d after = normal(f);
      if (after.norm() < 1e-4 * before.norm() || after.normalized().dot(before.normalized()) < 0.3) {
        ok = false;
        break;
      }
    }
    if (!ok) continue;

    for (int t : shared) {
      alive_triangle[t] = 0;
      --triangles;
      for (int k = 0; k < 3; ++k) {
        auto& list = vertex_triangles[m.triangles[t][k]];
        if (m.triangles[t][k] != from) list.erase(std::find(list.begin(), list.end(), t));
      }
    }
    for (int t : moved) {
      for (int k = 0; k < 3; ++k)
        if (m.triangles[t][k] == from) m.triangles[t][k] = to;
      vertex_triangles[to].push_back(t);
    }
    std::sort(vertex_triangles[to].begin(), vertex_triangles[to].end());
    vertex_triangles[from].clear();
    alive_vertex[from] = 0;
    quadric[to] += quadric[from];
    ++stamp[to];  // edges at `to` changed cost; edges elsewhere are re-checked when popped
    for (int n : neighbours(to)) {
      push(n, to);
      push(to, n);
    }
  }

  // Compact, keeping vertex and triangle order.
  std::vector<int> remap(nv, -1);
  WeightedMesh out;
  for (int v = 0; v < nv; ++v) {
    if (!alive_vertex[v] || vertex_triangles[v].empty()) continue;
    remap[v] = static_cast<int>(out.positions.size());
    out.positions.push_back(m.positions[v]);
    out.normals.push_back(m.normals[v]);
    out.joints.push_back(m.joints[v]);
    out.weights.push_back(m.weights[v]);
  }
  for (int t = 0; t < nt; ++t) {
    if (!alive_triangle[t]) continue;
    const Eigen::Vector3i& f = m.triangles[t];
    out.triangles.emplace_back(remap[f[0]], remap[f[1]], remap[f[2]]);
    out.triangle_part.push_back(m.triangle_part[t]);
  }
  m = std::move(out);
}

}  // namespace tangible::gen
