#include "render/morph_texels.h"

#include <bit>
#include <limits>
#include <string>

namespace tangible::render {

Result<MorphTexels> pack_morph_texels(const SkinnedMesh& mesh, int64_t max_texels) {
  const int nv = mesh.vertex_count();
  MorphTexels out;
  if (mesh.morphs.empty()) return out;
  const auto where = [&](size_t g) { return "morph group " + std::to_string(g) + " '" + mesh.morphs[g].name + "'"; };
  out.vertex_refs.assign(static_cast<size_t>(nv) * 2, 0);
  for (int v = 0; v < nv; ++v) out.vertex_refs[2 * v] = -1;
  int64_t texels = 0;
  for (size_t g = 0; g < mesh.morphs.size(); ++g) {
    const MorphGroup& group = mesh.morphs[g];
    const int n = group.vertex_count;
    if (group.first_vertex < 0 || n < 0 || static_cast<int64_t>(group.first_vertex) + n > nv)
      return Error{"skinned mesh renderer: " + where(g) + ": vertices " + std::to_string(group.first_vertex) + " + " +
                   std::to_string(n) + " reach past the mesh's " + std::to_string(nv)};
    for (int v = group.first_vertex; v < group.first_vertex + n; ++v) {
      if (out.vertex_refs[2 * v] >= 0)
        return Error{"skinned mesh renderer: " + where(g) + " overlaps group " +
                     std::to_string(out.vertex_refs[2 * v]) + " at vertex " + std::to_string(v)};
      out.vertex_refs[2 * v] = static_cast<int32_t>(g);
      out.vertex_refs[2 * v + 1] = v - group.first_vertex;
    }
    for (size_t k = 0; k < group.targets.size(); ++k) {
      const MorphTarget& t = group.targets[k];
      if (t.position_deltas.rows() != n || (t.normal_deltas.rows() != 0 && t.normal_deltas.rows() != n))
        return Error{"skinned mesh renderer: " + where(g) + ": target " + std::to_string(k) + " has " +
                     std::to_string(t.position_deltas.rows()) + " position and " + std::to_string(t.normal_deltas.rows()) +
                     " normal deltas for " + std::to_string(n) + " vertices"};
      texels += n * (t.normal_deltas.rows() ? 2 : 1);
    }
  }
  if (texels > max_texels || texels > std::numeric_limits<int32_t>::max())
    return Error{"skinned mesh renderer: the morph targets need " + std::to_string(texels) +
                 " texels, more than this GL's buffer textures hold (" + std::to_string(max_texels) + ")"};
  out.deltas.reserve(static_cast<size_t>(texels) * 4);
  const auto append = [&](const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& d) {
    for (Eigen::Index i = 0; i < d.rows(); ++i) out.deltas.insert(out.deltas.end(), {d(i, 0), d(i, 1), d(i, 2), 0.0f});
  };
  for (const MorphGroup& group : mesh.morphs) {
    out.group_first_channel.push_back(out.channel_count());
    const size_t first = out.targets.size();
    for (size_t k = 0; k < group.targets.size(); ++k) {
      MorphTexels::Target t;
      t.position_texel = out.texel_count();
      out.targets.push_back(t);
      append(group.targets[k].position_deltas);
    }
    for (size_t k = 0; k < group.targets.size(); ++k) {
      if (group.targets[k].normal_deltas.rows() == 0) continue;
      out.targets[first + k].normal_texel = out.texel_count();
      append(group.targets[k].normal_deltas);
    }
  }
  out.default_weights = default_morph_weights(mesh.morphs);
  return out;
}

Status active_morph_texels(const MorphTexels& texels, const std::vector<float>& weights_in, std::vector<int32_t>& out) {
  const std::vector<float>& weights = weights_in.empty() ? texels.default_weights : weights_in;
  if (static_cast<int>(weights.size()) != texels.channel_count())
    return Error{"skinned mesh renderer: " + std::to_string(weights.size()) + " morph weights for " +
                 std::to_string(texels.channel_count()) + " morph targets"};
  const int groups = texels.group_count();
  out.assign(static_cast<size_t>(groups) * 4, 0);
  for (int g = 0; g < groups; ++g) {
    const int end = g + 1 < groups ? texels.group_first_channel[g + 1] : texels.channel_count();
    out[4 * g] = static_cast<int32_t>(out.size() / 4);
    for (int m = texels.group_first_channel[g]; m < end; ++m) {
      if (weights[m] == 0.0f) continue;  // costs nothing on the GPU
      const MorphTexels::Target& t = texels.targets[m];
      out.insert(out.end(), {t.position_texel, t.normal_texel, std::bit_cast<int32_t>(weights[m]), 0});
    }
    out[4 * g + 1] = static_cast<int32_t>(out.size() / 4);
  }
  return {};
}

}  // namespace tangible::render
