#include "implicit_surface.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tangible::gen {
namespace {

constexpr double kOutside = 1e3;

double smooth_min(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

struct Box {
  Eigen::Vector3d lo, hi;
};

// The box outside which a shape cannot change the field (its bound plus the blend and a margin of grid
// cells, so that every grid point near the surface sees all its shapes).
Box influence_box(const Shape& s, double cell) {
  Box box;
  if (s.kind == Shape::kCapsule) {
    const double r = std::max(s.ra, s.rb);
    box.lo = s.a.cwiseMin(s.b).array() - r;
    box.hi = s.a.cwiseMax(s.b).array() + r;
  } else {
    const double r = s.radii.maxCoeff();
    box.lo = s.a.array() - r;
    box.hi = s.a.array() + r;
  }
  const double margin = s.blend + 3.0 * cell;
  box.lo.array() -= margin;
  box.hi.array() += margin;
  return box;
}

// What came before (f) with one more shape at signed distance d: smooth union, or smooth subtraction.
double combine(double f, const Shape& s, double d) {
  return s.subtract ? -smooth_min(-f, d, s.blend) : smooth_min(f, d, s.blend);
}

bool inside(const Box& b, const Eigen::Vector3d& p) {
  return (p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all();
}

Eigen::Vector3d gradient(const std::vector<Shape>& shapes, const Eigen::Vector3d& p, double cell) {
  const double e = 0.05 * cell;
  Eigen::Vector3d g;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[c] = e;
    g[c] = (field(shapes, p + d, cell) - field(shapes, p - d, cell)) / (2 * e);
  }
  return g;
}

}  // namespace

double shape_distance(const Shape& s, const Eigen::Vector3d& p) {
  if (s.kind == Shape::kCapsule) {
    const Eigen::Vector3d ab = s.b - s.a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (p - (s.a + t * ab)).norm() - (s.ra + t * (s.rb - s.ra));
  }
  const Eigen::Vector3d q = s.frame.transpose() * (p - s.a);
  const double k0 = q.cwiseQuotient(s.radii).norm();
  const double k1 = q.cwiseQuotient(s.radii.cwiseProduct(s.radii)).norm();
  if (k1 == 0) return -s.radii.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

double field(const std::vector<Shape>& shapes, const Eigen::Vector3d& p, double cell) {
  double f = kOutside;
  for (const Shape& s : shapes)
    if (inside(influence_box(s, cell), p)) f = combine(f, s, shape_distance(s, p));
  return f;
}

SurfaceMesh implicit_surface(const std::vector<Shape>& shapes, double cell) {
  SurfaceMesh out;
  if (shapes.empty()) return out;
  Box all = influence_box(shapes[0], cell);
  std::vector<Box> boxes;
  for (const Shape& s : shapes) {
    boxes.push_back(influence_box(s, cell));
    all.lo = all.lo.cwiseMin(boxes.back().lo);
    all.hi = all.hi.cwiseMax(boxes.back().hi);
  }
  const Eigen::Vector3d origin = all.lo;
  const Eigen::Vector3i n = (((all.hi - all.lo) / cell).array().ceil().cast<int>() + 2).matrix();
  auto point_index = [&](int i, int j, int k) { return (static_cast<size_t>(k) * n.y() + j) * n.x() + i; };
  auto point = [&](int i, int j, int k) { return Eigen::Vector3d(origin + cell * Eigen::Vector3d(i, j, k)); };

  // Field on the grid: each shape blends into the points of its influence box, in shape order (the same
  // order field() uses, so grid and exact values agree).
  std::vector<double> f(static_cast<size_t>(n.x()) * n.y() * n.z(), kOutside);
  for (size_t si = 0; si < shapes.size(); ++si) {
    const Eigen::Vector3i lo = ((boxes[si].lo - origin) / cell).array().ceil().cast<int>().max(0);
    const Eigen::Vector3i hi = ((boxes[si].hi - origin) / cell).array().floor().cast<int>().min(n.array() - 1);
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          double& v = f[point_index(i, j, k)];
          v = combine(v, shapes[si], shape_distance(shapes[si], point(i, j, k)));
        }
  }

  // Surface nets: one vertex per cell whose corners change sign, at the mean of its edge crossings.
  const Eigen::Vector3i nc = n.array() - 1;
  auto cell_index = [&](int i, int j, int k) { return (static_cast<size_t>(k) * nc.y() + j) * nc.x() + i; };
  std::vector<int> cell_vertex(static_cast<size_t>(nc.x()) * nc.y() * nc.z(), -1);
  static const std::array<std::array<int, 2>, 12> kEdges = {{{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                                              {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
  for (int k = 0; k < nc.z(); ++k)
    for (int j = 0; j < nc.y(); ++j)
      for (int i = 0; i < nc.x(); ++i) {
        std::array<double, 8> v;
        int mask = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = f[point_index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
          if (v[c] < 0) mask |= 1 << c;
        }
        if (mask == 0 || mask == 255) continue;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int count = 0;
        for (const auto& e : kEdges) {
          const bool in0 = v[e[0]] < 0, in1 = v[e[1]] < 0;
          if (in0 == in1) continue;
          const double t = v[e[0]] / (v[e[0]] - v[e[1]]);
          const Eigen::Vector3d c0((e[0] & 1), (e[0] >> 1) & 1, (e[0] >> 2) & 1);
          const Eigen::Vector3d c1((e[1] & 1), (e[1] >> 1) & 1, (e[1] >> 2) & 1);
          sum += c0 + t * (c1 - c0);
          ++count;
        }
        cell_vertex[cell_index(i, j, k)] = static_cast<int>(out.positions.size());
        out.positions.push_back(point(i, j, k) + cell * sum / count);
      }

  // One quad per grid edge with a sign change, joining the four cells around it.
  auto quad = [&](int a, int b, int c, int d) {
    // Split along the shorter diagonal.
    const auto& p = out.positions;
    if ((p[a] - p[c]).squaredNorm() <= (p[b] - p[d]).squaredNorm()) {
      out.triangles.emplace_back(a, b, c);
      out.triangles.emplace_back(a, c, d);
    } else {
      out.triangles.emplace_back(a, b, d);
      out.triangles.emplace_back(b, c, d);
    }
  };
  for (int k = 1; k < n.z() - 1; ++k)
    for (int j = 1; j < n.y() - 1; ++j)
      for (int i = 1; i < n.x() - 1; ++i) {
        const bool in = f[point_index(i, j, k)] < 0;
        for (int axis = 0; axis < 3; ++axis) {
          Eigen::Vector3i q(i, j, k);
          q[axis] += 1;
          if (q[axis] >= n[axis]) continue;
          const bool in_next = f[point_index(q.x(), q.y(), q.z())] < 0;
          if (in == in_next) continue;
          // The two other axes, in cyclic order so that (u, v) turns counter-clockwise about +axis.
          const int u = (axis + 1) % 3, w = (axis + 2) % 3;
          auto cv = [&](int du, int dw) {
            Eigen::Vector3i c(i, j, k);
            c[u] -= du;
            c[w] -= dw;
            return cell_vertex[cell_index(c.x(), c.y(), c.z())];
          };
          const int a = cv(1, 1), b = cv(0, 1), c = cv(0, 0), d = cv(1, 0);
          if (in)  // outward is +axis
            quad(a, b, c, d);
          else
            quad(a, d, c, b);
        }
      }

  // Project onto the exact zero set (a few Newton steps) and take the gradient as the normal.
  out.normals.resize(out.positions.size());
  for (size_t vi = 0; vi < out.positions.size(); ++vi) {
    Eigen::Vector3d p = out.positions[vi];
    for (int it = 0; it < 3; ++it) {
      const double d = field(shapes, p, cell);
      const Eigen::Vector3d g = gradient(shapes, p, cell);
      const double g2 = g.squaredNorm();
      if (g2 < 1e-12) break;
      Eigen::Vector3d step = d * g / g2;
      if (step.norm() > 0.5 * cell) step *= 0.5 * cell / step.norm();
      p -= step;
    }
    out.positions[vi] = p;
    const Eigen::Vector3d g = gradient(shapes, p, cell);
    out.normals[vi] = g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d::UnitY();
  }
  return out;
}

}  // namespace tangible::gen
