#include "membrane.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace tangible::gen {
namespace {


// A joint chain as a polyline: point and joint weights at arc-length fraction u in [0, 1].
struct Chain {
  std::vector<Eigen::Vector3d> points;  // joints, then the tip
  std::vector<int> joints;              // joint carrying each point
  std::vector<double> arc;              // cumulative length at each point

  Chain(const Creature& c, const std::vector<int>& chain, const std::vector<Eigen::Vector3d>& offsets,
        const Eigen::Vector3d& tip)
      : joints(chain) {
    for (size_t k = 0; k < chain.size(); ++k)
      points.push_back(c.positions[chain[k]] + (k < offsets.size() ? offsets[k] : Eigen::Vector3d::Zero()));
    points.push_back(tip);
    joints.push_back(chain.back());  // the tip rides on the last joint
    arc.push_back(0);
    for (size_t i = 1; i < points.size(); ++i) arc.push_back(arc.back() + (points[i] - points[i - 1]).norm());
  }
  double length() const { return arc.back(); }
  // Segment index and fraction within it.
  std::pair<int, double> locate(double u) const {
    const double s = std::clamp(u, 0.0, 1.0) * length();
    int k = 0;
    while (k + 2 < static_cast<int>(arc.size()) && arc[k + 1] < s) ++k;
    const double len = arc[k + 1] - arc[k];
    return {k, len > 0 ? (s - arc[k]) / len : 0.0};
  }
  Eigen::Vector3d at(double u) const {
    const auto [k, t] = locate(u);
    return points[k] + t * (points[k + 1] - points[k]);
  }
  // Weights move linearly from anchor k's joint to anchor k+1's joint along segment k.
  void weights(double u, double scale, std::map<int, double>& out) const {
    const auto [k, t] = locate(u);
    out[joints[k]] += scale * (1.0 - t);
    out[joints[k + 1]] += scale * t;
  }
};

}  // namespace

void add_membrane(const Creature& c, const Membrane& m, double cell, WeightedMesh& out) {
  const Chain a(c, m.chain_a, m.offset_a, m.tip_a), b(c, m.chain_b, m.offset_b, m.tip_b);
  const double step = 4.5 * cell;
  const int nu = std::max(4, static_cast<int>(std::ceil(std::max(a.length(), b.length()) / step)));
  const double width = std::max((a.points[0] - b.points[0]).norm(), (a.points.back() - b.points.back()).norm());
  const int nv = std::max(3, static_cast<int>(std::ceil(width / step)));
  auto param = [&](int i, int j, double& u, double& v) {
    v = double(j) / nv;
    u = double(i) / nu * (1.0 - m.sag * std::sin(std::numbers::pi * v));
  };
  auto surface = [&](double u, double v) { return Eigen::Vector3d((1 - v) * a.at(u) + v * b.at(u)); };

  const int rows = nu + 1, cols = nv + 1;
  std::vector<Eigen::Vector3d> mid(rows * cols), normal(rows * cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      double u, v;
      param(i, j, u, v);
      mid[i * cols + j] = surface(u, v);
    }
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const Eigen::Vector3d du = mid[std::min(i + 1, nu) * cols + j] - mid[std::max(i - 1, 0) * cols + j];
      const Eigen::Vector3d dv = mid[i * cols + std::min(j + 1, nv)] - mid[i * cols + std::max(j - 1, 0)];
      const Eigen::Vector3d n = du.cross(dv);
      normal[i * cols + j] = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitY();
    }

  const int base = static_cast<int>(out.positions.size());
  auto top = [&](int i, int j) { return base + i * cols + j; };
  auto bottom = [&](int i, int j) { return base + rows * cols + i * cols + j; };
  for (int side = 0; side < 2; ++side)
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        const double sign = side == 0 ? 1.0 : -1.0;
        const Eigen::Vector3d n = normal[i * cols + j];
        out.positions.push_back(mid[i * cols + j] + sign * 0.5 * m.thickness * n);
        out.normals.push_back(sign * n);
        double u, v;
        param(i, j, u, v);
        std::map<int, double> w;
        a.weights(u, 1.0 - v, w);
        b.weights(u, v, w);
        std::vector<std::pair<double, int>> sorted;
        for (const auto& [joint, weight] : w)
          if (weight > 1e-9) sorted.emplace_back(-weight, joint);
        std::sort(sorted.begin(), sorted.end());
        std::array<int, 4> js{-1, -1, -1, -1};
        std::array<double, 4> ws{0, 0, 0, 0};
        double total = 0;
        for (size_t k = 0; k < sorted.size() && k < 4; ++k) total += -sorted[k].first;
        for (size_t k = 0; k < sorted.size() && k < 4; ++k) {
          js[k] = sorted[k].second;
          ws[k] = -sorted[k].first / total;
        }
        out.joints.push_back(js);
        out.weights.push_back(ws);
      }
  auto tri = [&](int p, int q, int r) {
    out.triangles.emplace_back(p, q, r);
    out.triangle_part.push_back(m.part);
  };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      tri(top(i, j), top(i + 1, j), top(i + 1, j + 1));
      tri(top(i, j), top(i + 1, j + 1), top(i, j + 1));
      tri(bottom(i, j), bottom(i + 1, j + 1), bottom(i + 1, j));
      tri(bottom(i, j), bottom(i, j + 1), bottom(i + 1, j + 1));
    }
  // Walls along the boundary, walked counter-clockwise in (u, v).
  std::vector<std::pair<int, int>> loop;
  for (int i = 0; i < nu; ++i) loop.emplace_back(i, 0);
  for (int j = 0; j < nv; ++j) loop.emplace_back(nu, j);
  for (int i = nu; i > 0; --i) loop.emplace_back(i, nv);
  for (int j = nv; j > 0; --j) loop.emplace_back(0, j);
  for (size_t e = 0; e < loop.size(); ++e) {
    const auto [pi, pj] = loop[e];
    const auto [qi, qj] = loop[(e + 1) % loop.size()];
    tri(bottom(pi, pj), bottom(qi, qj), top(qi, qj));
    tri(bottom(pi, pj), top(qi, qj), top(pi, pj));
  }
}

}  // namespace tangible::gen
