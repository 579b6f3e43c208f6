// morphing: CPU morph targets (blend shapes), the reference that the GPU renderer is tested against, and
// the sampling of a clip's weight tracks.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/rig/clip.h"
#include "core/rig/skinned_mesh.h"

namespace tangible {

using VertexRows3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Inputs:  mesh     #V vertices in world bind space, with its morph groups
//          weights  #M morph weights in channel order (morph_targets.h); empty (or any other size): the defaults
// Outputs: positions #V x 3 = mesh.positions + sum over channels of weight * position delta;
//          normals   #V x 3 (may be null): mesh.normals + the weighted normal deltas, renormalised.
//          Both world bind space. Vertices outside every group are copied.
void morph_bind_vertices(const SkinnedMesh& mesh, const std::vector<float>& weights, VertexRows3f& positions,
                         VertexRows3f* normals);

// Value of a weight track at time t (seconds, clamped to its key range), per the glTF spec's interpolation
// of scalars: #T weights written to out[0 .. #T). target_count = #T of the track's group.
void sample_weight_track(const WeightTrack& track, int target_count, double t, float* out);

// Inputs:  groups   the rig's morph groups (SkinnedMesh::morphs)
//          clip     its weight tracks (a track naming no group, or whose value count is not #K x #T, or
//                   3 #K x #T for CUBICSPLINE, is skipped)
//          t        seconds
// Output:  weights  #M: the defaults, overwritten by the clip's tracks at t. Empty when the rig has no morphs.
void sample_clip_weights(const std::vector<MorphGroup>& groups, const Clip& clip, double t,
                         std::vector<float>& weights);

}  // namespace tangible
