#include "render/closed_surface.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

namespace tangible::render {

namespace {

struct PositionHash {
  size_t operator()(const std::array<float, 3>& p) const {
    size_t h = 1469598103934665603ull;
    for (float f : p) {
      uint32_t bits = 0;
      std::memcpy(&bits, &f, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
    return h;
  }
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<SurfaceClosure> triangle_closure(const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                                             const std::vector<uint32_t>& indices) {
  const size_t triangles = indices.size() / 3;
  std::vector<SurfaceClosure> out(triangles, SurfaceClosure::kOpen);
  // Weld: one id per distinct position (+0 and -0 are the same point).
  std::unordered_map<std::array<float, 3>, int, PositionHash> ids;
  std::vector<int> welded(3 * triangles);
  for (size_t k = 0; k < welded.size(); ++k) {
    const uint32_t v = indices[k];
    if (v >= static_cast<uint32_t>(positions.rows())) return out;
    const std::array<float, 3> p{positions(v, 0) + 0.0f, positions(v, 1) + 0.0f, positions(v, 2) + 0.0f};
    welded[k] = ids.emplace(p, static_cast<int>(ids.size())).first->second;
  }
  const auto degenerate = [&](size_t t) {
    const int a = welded[3 * t], b = welded[3 * t + 1], c = welded[3 * t + 2];
    return a == b || b == c || c == a;
  };
  const auto key = [](int a, int b) { return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b); };
  // Directed edge -> how often it occurs and the last triangle running it.
  std::unordered_map<uint64_t, std::pair<int, int>> edges;
  for (size_t t = 0; t < triangles; ++t) {
    if (degenerate(t)) continue;
    for (int e = 0; e < 3; ++e) {
      auto& [count, triangle] = edges[key(welded[3 * t + e], welded[3 * t + (e + 1) % 3])];
      ++count;
      triangle = static_cast<int>(t);
    }
  }
  // Pieces: triangles joined across manifold edges (run once each way), which also makes each piece's
  // winding consistent. Edges where more than two triangles meet (decimation pinches) join nothing.
  std::vector<int> parent(triangles);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [k, use] : edges) {
    const auto reverse = edges.find(key(static_cast<int>(k & 0xffffffffu), static_cast<int>(k >> 32)));
    if (use.first == 1 && reverse != edges.end() && reverse->second.first == 1)
      parent[find_root(parent, use.second)] = find_root(parent, reverse->second.second);
  }
  // A piece is closed when, within it, every edge is run as often one way as the other (so a pinched edge
  // whose four triangles all belong to the piece still closes it).
  struct Use {
    int piece, lo, hi, sign;
    bool operator<(const Use& o) const { return std::tie(piece, lo, hi) < std::tie(o.piece, o.lo, o.hi); }
  };
  std::vector<Use> uses;
  uses.reserve(3 * triangles);
  for (size_t t = 0; t < triangles; ++t) {
    if (degenerate(t)) continue;
    const int piece = find_root(parent, static_cast<int>(t));
    for (int e = 0; e < 3; ++e) {
      const int a = welded[3 * t + e], b = welded[3 * t + (e + 1) % 3];
      uses.push_back(Use{piece, std::min(a, b), std::max(a, b), a < b ? 1 : -1});
    }
  }
  std::sort(uses.begin(), uses.end());
  std::vector<char> open(triangles, 0);
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    int balance = 0;
    for (; j < uses.size() && !(uses[i] < uses[j]); ++j) balance += uses[j].sign;
    if (balance != 0) open[uses[i].piece] = 1;
    i = j;
  }
  // Orientation of each piece: the sign of its enclosed volume (divergence theorem).
  std::vector<double> volume(triangles, 0.0);
  for (size_t t = 0; t < triangles; ++t) {
    if (degenerate(t)) continue;
    const auto p = [&](int e) { return positions.row(indices[3 * t + e]).cast<double>().eval(); };
    const Eigen::RowVector3d a = p(0), b = p(1), c = p(2);
    volume[find_root(parent, static_cast<int>(t))] += a.dot(b.cross(c)) / 6.0;
  }
  for (size_t t = 0; t < triangles; ++t) {
    const int piece = find_root(parent, static_cast<int>(t));
    if (degenerate(t) || open[piece]) continue;
    if (volume[piece] > 0.0) out[t] = SurfaceClosure::kOutward;
    else if (volume[piece] < 0.0) out[t] = SurfaceClosure::kInward;
  }
  return out;
}

}  // namespace tangible::render
