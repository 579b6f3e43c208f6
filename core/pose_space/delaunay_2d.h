// delaunay_2d: Delaunay triangulation of a 2D point set (CGAL, hidden in delaunay_2d.cpp), returned as
// plain index data so that hot loops never touch CGAL.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/common/result.h"

namespace tangible {

struct Delaunay2d {
  // 0: all points coincide (or one point), 1: all points collinear, 2: at least one triangle.
  int dimension = 0;
  std::vector<Eigen::Vector2d> points;        // #P input points (any unit)
  std::vector<std::array<int, 3>> triangles;  // #T counter-clockwise vertex indices into points
  // dimension 2: #H boundary edges, counter-clockwise (edge k runs hull[k][0] -> hull[k][1]).
  // dimension 1: the distinct points in order along the line, as consecutive segments.
  std::vector<std::array<int, 2>> hull;
  // Indices of points that coincide with an earlier point (CGAL keeps only the first): they are in no
  // triangle or hull edge.
  std::vector<int> duplicates;
};

// Inputs:  points  #P 2D points; #P >= 1, every coordinate finite.
// Errors:  empty input, non-finite coordinates (naming the point).
Result<Delaunay2d> delaunay_2d(const std::vector<Eigen::Vector2d>& points);

// Reference point location with CGAL itself (slow: rebuilds the triangulation; for tests): for each
// query, the index into tri.triangles of the face containing it, or -1 when CGAL locates it to an
// infinite face (outside the hull) or the triangulation has no triangle.
std::vector<int> delaunay_2d_locate_reference(const Delaunay2d& tri,
                                              const std::vector<Eigen::Vector2d>& queries);

}  // namespace tangible
