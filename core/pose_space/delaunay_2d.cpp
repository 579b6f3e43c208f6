// The only translation unit that includes CGAL (it costs ~9 s and ~0.7 GB to compile).
#include "core/pose_space/delaunay_2d.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace tangible {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Triangulation = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using CgalPoint = Kernel::Point_2;

// Inserts the points in order; returns for every input point the index of the point CGAL kept for it.
std::vector<int> insert_all(Triangulation& t, const std::vector<Eigen::Vector2d>& points) {
  std::vector<int> kept(points.size());
  Triangulation::Face_handle hint;
  for (size_t i = 0; i < points.size(); ++i) {
    const CgalPoint p(points[i].x(), points[i].y());
    const size_t before = t.number_of_vertices();
    Triangulation::Vertex_handle v = t.insert(p, hint);
    if (t.number_of_vertices() > before) v->info() = static_cast<int>(i);
    kept[i] = v->info();
    hint = v->face();
  }
  return kept;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

Result<Delaunay2d> delaunay_2d(const std::vector<Eigen::Vector2d>& points) {
  if (points.empty()) return Error{"delaunay_2d: no points"};
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) return Error{"delaunay_2d: point " + std::to_string(i) + " is not finite"};

  Triangulation t;
  const std::vector<int> kept = insert_all(t, points);
  Delaunay2d out;
  out.points = points;
  for (size_t i = 0; i < kept.size(); ++i)
    if (kept[i] != static_cast<int>(i)) out.duplicates.push_back(static_cast<int>(i));
  out.dimension = std::max(0, t.dimension());

  if (out.dimension == 2) {
    for (auto f = t.finite_faces_begin(); f != t.finite_faces_end(); ++f)
      out.triangles.push_back(
          {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});  // CGAL: CCW
    for (auto f = t.all_faces_begin(); f != t.all_faces_end(); ++f) {
      if (!t.is_infinite(f)) continue;
      const int inf = f->index(t.infinite_vertex());
      // In the infinite face (CCW) the finite edge runs cw(inf) -> ccw(inf) seen from outside, so the
      // finite neighbour sees it the other way round: ccw(inf) -> cw(inf) keeps the inside on the left.
      out.hull.push_back(
          {f->vertex(Triangulation::ccw(inf))->info(), f->vertex(Triangulation::cw(inf))->info()});
    }
    // Make sure the inside is on the left (cheap check against the centroid of the kept points).
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& tri : out.triangles)
      centroid += (points[tri[0]] + points[tri[1]] + points[tri[2]]) / 3.0;
    centroid /= static_cast<double>(out.triangles.size());
    for (auto& e : out.hull)
      if (cross(points[e[1]] - points[e[0]], centroid - points[e[0]]) < 0) std::swap(e[0], e[1]);
  } else if (out.dimension == 1) {
    // Distinct points sorted along the line through the two farthest-apart ones.
    std::vector<int> distinct;
    for (size_t i = 0; i < kept.size(); ++i)
      if (kept[i] == static_cast<int>(i)) distinct.push_back(static_cast<int>(i));
    int a = distinct[0], b = distinct[0];
    double best = -1;
    for (int i : distinct)
      for (int j : distinct)
        if ((points[i] - points[j]).squaredNorm() > best)
          best = (points[i] - points[j]).squaredNorm(), a = i, b = j;
    const Eigen::Vector2d dir = (points[b] - points[a]).normalized();
    std::sort(distinct.begin(), distinct.end(), [&](int i, int j) {
      return (points[i] - points[a]).dot(dir) < (points[j] - points[a]).dot(dir);
    });
    for (size_t k = 0; k + 1 < distinct.size(); ++k) out.hull.push_back({distinct[k], distinct[k + 1]});
  }
  return out;
}

std::vector<int> delaunay_2d_locate_reference(const Delaunay2d& tri,
                                              const std::vector<Eigen::Vector2d>& queries) {
  Triangulation t;
  insert_all(t, tri.points);
  std::map<std::array<int, 3>, int> index;  // sorted vertex triple -> triangle index
  for (size_t k = 0; k < tri.triangles.size(); ++k) {
    std::array<int, 3> key = tri.triangles[k];
    std::sort(key.begin(), key.end());
    index[key] = static_cast<int>(k);
  }
  std::vector<int> out;
  for (const Eigen::Vector2d& q : queries) {
    if (t.dimension() < 2) {
      out.push_back(-1);
      continue;
    }
    Triangulation::Face_handle f = t.locate(CgalPoint(q.x(), q.y()));
    if (f == nullptr || t.is_infinite(f)) {
      out.push_back(-1);
      continue;
    }
    std::array<int, 3> key = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::sort(key.begin(), key.end());
    const auto it = index.find(key);
    out.push_back(it == index.end() ? -1 : it->second);
  }
  return out;
}

}  // namespace tangible
