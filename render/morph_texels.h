// morph_texels: the GPU layout of a SkinnedMesh's morph targets (core/rig/morph_targets.h), built once on
// the CPU, and the per-frame list of the targets whose weight is not zero. SkinnedMeshRenderer uploads both
// as buffer textures and its vertex shader adds the deltas before skinning; kept apart from GL so that the
// layout can be checked without a context.
//
// Deltas (a samplerBuffer, RGBA32F, xyz = delta in world bind space, metres; w = 0): per group, per target,
// that target's #n position deltas in the group's vertex order, then, for the targets that have them, their
// #n normal deltas. A target covers its group's range only (no #M x #V block), and targets are contiguous so
// that neighbouring vertices (the shader's SIMD lanes) read neighbouring texels.
//
// Per vertex (one ivec2 attribute, only for meshes with morphs): (group, index within the group), group -1
// for a vertex in no group, which then costs one comparison.
//
// Active list (an isamplerBuffer, RGBA32I), rewritten per frame: texel g < #G is group g's range
// [x, y) of entries; each entry is (first position texel, first normal texel or -1, weight as float bits, 0)
// of one target with a non-zero weight, in channel order (the order core/rig/morphing.h adds them in).
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/result.h"
#include "core/rig/skinned_mesh.h"

namespace tangible::render {

struct MorphTexels {
  std::vector<float> deltas;         // 4 floats per texel, see above
  std::vector<int32_t> vertex_refs;  // #V x 2: (group or -1, index within the group)
  struct Target {
    int32_t position_texel = 0;  // first of its #n position deltas
    int32_t normal_texel = -1;   // first of its #n normal deltas, -1: the target has none
  };
  std::vector<Target> targets;             // #M, channel order
  std::vector<int> group_first_channel;    // #G
  std::vector<float> default_weights;      // #M
  int group_count() const { return static_cast<int>(group_first_channel.size()); }
  int channel_count() const { return static_cast<int>(targets.size()); }
  int texel_count() const { return static_cast<int>(deltas.size() / 4); }
};

// Checks the groups (inside the mesh, not overlapping, every target's deltas #n rows, normals #n or 0 rows)
// and packs them; `max_texels` is the GL's GL_MAX_TEXTURE_BUFFER_SIZE. A mesh without groups gives empty
// texels.
Result<MorphTexels> pack_morph_texels(const SkinnedMesh& mesh, int64_t max_texels);

// The active list for `weights` (#M in channel order, or empty: the defaults), 4 ints per texel, #G + the
// number of non-zero weights texels, written to `out` (resized). Weights of another size are an error.
Status active_morph_texels(const MorphTexels& texels, const std::vector<float>& weights, std::vector<int32_t>& out);

}  // namespace tangible::render
