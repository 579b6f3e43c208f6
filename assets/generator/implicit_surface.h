// implicit_surface: the closed surface of the smooth union of a creature's shapes (tapered capsules and
// ellipsoids), meshed by surface nets on a regular grid and projected onto the exact zero set.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "creature.h"

namespace tangible::gen {

struct SurfaceMesh {
  std::vector<Eigen::Vector3d> positions;  // #V, world bind space (metres)
  std::vector<Eigen::Vector3d> normals;    // #V unit outward normals (field gradient)
  std::vector<Eigen::Vector3i> triangles;  // #F, counter-clockwise seen from outside
};

// Signed distance (approximately; negative inside) of one shape at p.
double shape_distance(const Shape& s, const Eigen::Vector3d& p);

// The blended field of all shapes at p (what the mesher contours).
double field(const std::vector<Shape>& shapes, const Eigen::Vector3d& p, double cell);

// Meshes the zero set of field() with grid spacing `cell` (metres).
SurfaceMesh implicit_surface(const std::vector<Shape>& shapes, double cell);

}  // namespace tangible::gen
