// The skin-weight stage of a primitive (see gltf_primitive.h).
#include <algorithm>
#include <cmath>
#include <utility>

#include "io/gltf_primitive.h"

namespace tangible::io {
namespace {

// Weights whose sum is off 1 by more than this are counted as renormalised (float round-off in exporters
// stays near 1e-7; the non-normalised files of the corpus are off by 1e-2 or more). All are renormalised.
constexpr double kWeightSumTolerance = 1e-4;

// The influences of JOINTS_n / WEIGHTS_n for every set n, as (weight, skeleton joint) with weight > 0.
// Marks the joints with a weight as deforming.
Result<std::vector<std::vector<std::pair<float, int>>>> read_influences(const PrimitiveSource& src,
                                                                        Rig& rig) {
  const auto& m = src.doc.model;
  const tinygltf::Skin& skin = m.skins[src.node().skin];
  const size_t skin_joints = skin.joints.size();
  const size_t nv = src.vertex_count;
  std::vector<std::vector<std::pair<float, int>>> influences(nv);
  int sets = 0;
  for (int set = 0;; ++set) {
    const std::string jname = "JOINTS_" + std::to_string(set), wname = "WEIGHTS_" + std::to_string(set);
    const int ja = src.attribute(jname);
    const int wa = src.attribute(wname);
    if (ja < 0 && wa < 0) break;
    const std::string juser = src.attribute_path(jname), wuser = src.attribute_path(wname);
    if (ja < 0 || wa < 0)
      return src.error(src.path + ": has " + (ja < 0 ? wname : jname) + " without " +
                       (ja < 0 ? jname : wname));
    if (Status st = check_accessor_format(
            src.doc, ja, juser, {TINYGLTF_TYPE_VEC4},
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        !st)
      return Error{st.error()};
    if (m.accessors[ja].normalized)
      return src.error(accessor_name(ja, juser) + ": joint indices must not be normalized");
    if (Status st =
            check_accessor_format(src.doc, wa, wuser, {TINYGLTF_TYPE_VEC4},
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        !st)
      return Error{st.error()};
    if (Status st = src.check_vertex_count(ja, juser); !st) return Error{st.error()};
    if (Status st = src.check_vertex_count(wa, wuser); !st) return Error{st.error()};
    auto jd = read_accessor(src.doc, ja, juser);
    if (!jd) return Error{jd.error()};
    auto wd = read_accessor(src.doc, wa, wuser);
    if (!wd) return Error{wd.error()};
    for (size_t v = 0; v < nv; ++v)
      for (int c = 0; c < 4; ++c) {
        const double w = wd->at(v, c);
        if (!(w > 0.0)) continue;  // zero (and negative) weights are unused, whatever their joint index
        const double k = jd->at(v, c);
        if (k >= double(skin_joints))
          return src.error(accessor_name(ja, juser) + ": joint index " + std::to_string(uint64_t(k)) +
                           " at vertex " + std::to_string(v) + " is out of range for skins/" +
                           std::to_string(src.node().skin) + " (" + std::to_string(skin_joints) + " joints)");
        const int joint = src.frames.node_joint[skin.joints[size_t(k)]];
        rig.skeleton.deforming[joint] = 1;
        influences[v].push_back({static_cast<float>(w), joint});
      }
    ++sets;
  }
  if (sets == 0)
    return src.error(src.path + ": nodes/" + std::to_string(src.node_index) +
                     " has a skin but the primitive has no JOINTS_0 / WEIGHTS_0");
  return influences;
}

}  // namespace

// Skinned primitive: at most kMaxInfluences influences per vertex (the largest), renormalised to sum 1.
Status read_skin_weights(const PrimitiveSource& src, Rig& rig, MeshCounters& counters,
                         PrimitiveVertices& out) {
  auto influences = read_influences(src, rig);
  if (!influences) return Error{influences.error()};
  const tinygltf::Skin& skin = src.doc.model.skins[src.node().skin];
  const size_t nv = src.vertex_count;
  out.joints.assign(nv, JointRow{});
  out.weights.assign(nv, WeightRow{});
  for (size_t v = 0; v < nv; ++v) {
    auto& inf = (*influences)[v];
    if (inf.size() > size_t(kMaxInfluences)) {
      std::partial_sort(inf.begin(), inf.begin() + kMaxInfluences, inf.end(),
                        [](const auto& a, const auto& b) { return a.first > b.first; });
      inf.resize(kMaxInfluences);
      ++counters.extra_influences;
    }
    double sum = 0.0;
    for (const auto& [w, j] : inf) sum += w;
    if (inf.empty() || !(sum > 0.0)) {
      // No weight at all: the vertex follows the skin's first joint rather than collapsing to the origin.
      out.joints[v][0] = static_cast<uint16_t>(src.frames.node_joint[skin.joints[0]]);
      out.weights[v][0] = 1.0f;
      ++counters.zero_weight_vertices;
      ++rig.report.renormalised_weights;
      continue;
    }
    if (std::abs(sum - 1.0) > kWeightSumTolerance) ++rig.report.renormalised_weights;
    for (size_t k = 0; k < inf.size(); ++k) {
      out.joints[v][k] = static_cast<uint16_t>(inf[k].second);
      out.weights[v][k] = static_cast<float>(inf[k].first / sum);
    }
  }
  return {};
}

// Rigid primitive: every vertex on src.rigid_joint with weight 1.
void rigid_weights(const PrimitiveSource& src, Rig& rig, PrimitiveVertices& out) {
  JointRow j{};
  WeightRow w{};
  j[0] = static_cast<uint16_t>(src.rigid_joint);
  w[0] = 1.0f;
  out.joints.assign(src.vertex_count, j);
  out.weights.assign(src.vertex_count, w);
  rig.report.rigid_mesh_vertices += static_cast<int>(src.vertex_count);
}

}  // namespace tangible::io
