// mesh_decimation: quadric-error edge collapse of a skinned mesh down to a triangle budget. Collapses are
// half-edge (a vertex moves onto a neighbour), so every kept vertex keeps its exact position, normal and
// skin weights. A collapse is refused when it would break the surface (link condition), flip or squash a
// triangle, or join two material parts' boundary in a way that loses the seam.
#pragma once

#include "membrane.h"

namespace tangible::gen {

// Reduces `mesh` (closed, consistently oriented) to at most `max_triangles` triangles where possible.
// Deterministic: ties are broken by vertex indices.
void decimate(WeightedMesh& mesh, int max_triangles);

}  // namespace tangible::gen
