// membrane: a wing membrane panel as a thin closed slab between two joint chains, with skin weights that
// follow the chains (each side's weight moves linearly from one joint to the next along its chain).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "creature.h"

namespace tangible::gen {

struct WeightedMesh {
  std::vector<Eigen::Vector3d> positions;  // #V world bind space
  std::vector<Eigen::Vector3d> normals;    // #V unit
  std::vector<Eigen::Vector3i> triangles;  // #F counter-clockwise from outside
  std::vector<std::array<int, 4>> joints;  // #V influences (-1 unused)
  std::vector<std::array<double, 4>> weights;  // #V, sum 1
  std::vector<int> triangle_part;          // #F part index
};

// Appends the slab of membrane `m` to `out`. `cell` sets the patch resolution (metres).
void add_membrane(const Creature& c, const Membrane& m, double cell, WeightedMesh& out);

}  // namespace tangible::gen
