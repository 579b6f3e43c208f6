// node_weights: how much skin surface each skeleton node controls (paper §3.2), the W of Eq. (1).
//
// The surface a node moves is the skin around it plus everything in its subtree; subtracting the
// subtree areas (paper) leaves the area that the node controls directly, so each piece of surface is
// counted once. With vertex area a_v (a third of its triangles' areas) and skin weights s_vj this is
//   w_j = sum_v a_v * s_vj,
// and sum_j w_j equals the mesh area. Weights of non-deforming joints are 0.
#pragma once

#include <vector>

#include "core/rig/skeleton.h"
#include "core/rig/skinned_mesh.h"

namespace tangible {

// Inputs:  skeleton  #J joints (deforming flags used)
//          mesh      skinned mesh in world bind space; may be empty
// Output:  #J weights in squared file units (world bind space). When the mesh is empty or covers no
//          deforming joint, every deforming joint gets weight 1 (uniform fallback; *used_fallback = true).
std::vector<double> node_weights(const Skeleton& skeleton, const SkinnedMesh& mesh, bool* used_fallback = nullptr);

}  // namespace tangible
