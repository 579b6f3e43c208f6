// The skin-weight stage of a primitive (gltf_skin_weights.h; read_skin_weights in gltf_primitive.h).
#include "io/gltf_skin_weights.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "io/gltf_accessor.h"
#include "io/gltf_primitive.h"

namespace tangible::io {
namespace {

// Weights whose sum is off 1 by more than this are counted as renormalised (float round-off in exporters
// stays near 1e-7; the non-normalised files of the corpus are off by 1e-2 or more). All are renormalised.
constexpr double kWeightSumTolerance = 1e-4;

using Influences = std::vector<std::vector<std::pair<float, int>>>;  // #vertices (weight > 0, skin joint)

struct WeightSource {
  const GltfDocument& doc;
  const tinygltf::Primitive& prim;
  int skin = -1;
  int node = -1;
  std::string path;  // "meshes/<m>/primitives/<p>"
  int attribute(const std::string& name) const {
    auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  }
};

// Every JOINTS_n / WEIGHTS_n set; `nan_rows[v]` set where a weight entry is NaN.
Result<Influences> read_weight_sets(const WeightSource& ws, size_t nv, std::vector<uint8_t>& nan_rows) {
  const auto& m = ws.doc.model;
  const std::string& file = ws.doc.filename;
  const size_t skin_joints = m.skins[ws.skin].joints.size();
  Influences influences(nv);
  nan_rows.assign(nv, 0);
  int sets = 0;
  for (int set = 0;; ++set) {
    const std::string jname = "JOINTS_" + std::to_string(set), wname = "WEIGHTS_" + std::to_string(set);
    const int ja = ws.attribute(jname), wa = ws.attribute(wname);
    if (ja < 0 && wa < 0) break;
    const std::string juser = ws.path + "/attributes/" + jname, wuser = ws.path + "/attributes/" + wname;
    if (ja < 0 || wa < 0)
      return Error{file + ": " + ws.path + ": has " + (ja < 0 ? wname : jname) + " without " +
                   (ja < 0 ? jname : wname)};
    if (Status st = check_accessor_format(
            ws.doc, ja, juser, {TINYGLTF_TYPE_VEC4},
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        !st)
      return Error{st.error()};
    if (m.accessors[ja].normalized)
      return Error{file + ": " + accessor_name(ja, juser) + ": joint indices must not be normalized"};
    if (Status st =
            check_accessor_format(ws.doc, wa, wuser, {TINYGLTF_TYPE_VEC4},
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        !st)
      return Error{st.error()};
    for (const auto& [acc, user] : {std::pair{ja, juser}, std::pair{wa, wuser}})
      if (m.accessors[acc].count != nv)
        return Error{file + ": " + accessor_name(acc, user) + ": has " +
                     std::to_string(m.accessors[acc].count) + " elements but POSITION has " +
                     std::to_string(nv)};
    auto jd = read_accessor(ws.doc, ja, juser);
    if (!jd) return Error{jd.error()};
    auto wd = read_accessor(ws.doc, wa, wuser, NonFinite::kKeepNaN);
    if (!wd) return Error{wd.error()};
    for (size_t v = 0; v < nv; ++v)
      for (int c = 0; c < 4; ++c) {
        const double w = wd->at(v, c);
        if (std::isnan(w)) nan_rows[v] = 1;
        if (!(w > 0.0)) continue;  // zero, negative and NaN weights are unused, whatever their joint index
        const double k = jd->at(v, c);
        if (k >= double(skin_joints))
          return Error{file + ": " + accessor_name(ja, juser) + ": joint index " +
                       std::to_string(uint64_t(k)) + " at vertex " + std::to_string(v) +
                       " is out of range for skins/" + std::to_string(ws.skin) + " (" +
                       std::to_string(skin_joints) + " joints)"};
        influences[v].push_back({static_cast<float>(w), static_cast<int>(k)});
      }
    ++sets;
  }
  if (sets == 0)
    return Error{file + ": " + ws.path + ": nodes/" + std::to_string(ws.node) +
                 " has a skin but the primitive has no JOINTS_0 / WEIGHTS_0"};
  return influences;
}

// Mesh edges of the primitive (adjacency lists), from its triangles; indices out of range are skipped.
Result<std::vector<std::vector<uint32_t>>> primitive_adjacency(const WeightSource& ws, size_t nv) {
  std::vector<uint32_t> elements;
  if (ws.prim.indices >= 0) {
    auto id = read_accessor(ws.doc, ws.prim.indices, ws.path + "/indices");
    if (!id) return Error{id.error()};
    for (double i : id->values) elements.push_back(i < double(nv) ? static_cast<uint32_t>(i) : uint32_t(nv));
  } else {
    for (size_t k = 0; k < nv; ++k) elements.push_back(static_cast<uint32_t>(k));
  }
  const std::vector<uint32_t> tri =
      triangulate_elements(elements, ws.prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : ws.prim.mode);
  std::vector<std::vector<uint32_t>> adjacent(nv);
  for (size_t t = 0; t + 2 < tri.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tri[t + k], b = tri[t + (k + 1) % 3];
      if (a >= nv || b >= nv || a == b) continue;
      adjacent[a].push_back(b);
      adjacent[b].push_back(a);
    }
  return adjacent;
}

// For each vertex with good[v] == 0: the weighted vertex it copies, found level by level through the mesh
// edges (a vertex reached at level L takes, among its neighbours reached at level L-1, the source nearest
// to it), else the nearest weighted vertex by distance. -1 where there is no weighted vertex at all.
std::vector<int> repair_sources(const std::vector<uint8_t>& good, const std::vector<Eigen::Vector3d>& pos,
                                const std::vector<std::vector<uint32_t>>& adjacent, int& by_edges,
                                int& by_distance) {
  const size_t nv = good.size();
  std::vector<int> source(nv, -1), level(nv, -1);
  std::vector<uint32_t> frontier;
  for (size_t v = 0; v < nv; ++v)
    if (good[v]) {
      source[v] = static_cast<int>(v);
      level[v] = 0;
      frontier.push_back(static_cast<uint32_t>(v));
    }
  if (frontier.empty()) return source;
  for (int l = 1; !frontier.empty(); ++l) {
    std::vector<uint32_t> next;
    for (uint32_t u : frontier)
      for (uint32_t w : adjacent[u])
        if (level[w] < 0) {
          level[w] = l;
          next.push_back(w);
        }
    for (uint32_t w : next) {
      double best = std::numeric_limits<double>::infinity();
      for (uint32_t u : adjacent[w])
        if (level[u] == l - 1) {
          const double d = (pos[source[u]] - pos[w]).squaredNorm();
          if (d < best) best = d, source[w] = source[u];
        }
      ++by_edges;
    }
    frontier = std::move(next);
  }
  for (size_t v = 0; v < nv; ++v) {
    if (level[v] >= 0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < nv; ++g)
      if (good[g] && (pos[g] - pos[v]).squaredNorm() < best)
        best = (pos[g] - pos[v]).squaredNorm(), source[v] = int(g);
    ++by_distance;
  }
  return source;
}

// The skin joint a primitive's unweighted vertices follow when nothing can be copied: the joint at or
// above the mesh node, else the skin's first joint.
int node_skin_joint(const GltfDocument& doc, int node_index, const tinygltf::Skin& skin) {
  for (int a = node_index; a >= 0; a = doc.parent[a]) {
    auto it = std::find(skin.joints.begin(), skin.joints.end(), a);
    if (it != skin.joints.end()) return static_cast<int>(it - skin.joints.begin());
  }
  return 0;
}

}  // namespace

Result<SkinWeightRows> read_skin_weight_rows(const GltfDocument& doc, int node_index, int primitive_index) {
  const auto& m = doc.model;
  const tinygltf::Node& node = m.nodes[node_index];
  WeightSource ws{doc, m.meshes[node.mesh].primitives[primitive_index], node.skin, node_index,
                  "meshes/" + std::to_string(node.mesh) + "/primitives/" + std::to_string(primitive_index)};
  const int pos_acc = ws.attribute("POSITION");
  if (pos_acc < 0) return Error{doc.filename + ": " + ws.path + ": has no POSITION attribute"};
  const size_t nv = m.accessors[pos_acc].count;
  const tinygltf::Skin& skin = m.skins[node.skin];
  std::vector<uint8_t> nan_rows;
  auto influences = read_weight_sets(ws, nv, nan_rows);
  if (!influences) return Error{influences.error()};

  SkinWeightRows out;
  out.joints.assign(nv, {});
  out.weights.assign(nv, {});
  out.weighted.assign(skin.joints.size(), 0);
  std::vector<uint8_t> good(nv, 0);
  for (size_t v = 0; v < nv; ++v) {
    auto& inf = (*influences)[v];
    if (inf.size() > size_t(kMaxInfluences)) {
      std::partial_sort(inf.begin(), inf.begin() + kMaxInfluences, inf.end(),
                        [](const auto& a, const auto& b) { return a.first > b.first; });
      inf.resize(kMaxInfluences);
      ++out.extra_influences;
    }
    double sum = 0.0;
    for (const auto& [w, j] : inf) sum += w;
    if (inf.empty() || !(sum > 0.0)) continue;  // repaired below
    good[v] = 1;
    if (nan_rows[v]) ++out.partial_nan;
    if (std::abs(sum - 1.0) > kWeightSumTolerance || nan_rows[v]) ++out.renormalised;
    for (size_t k = 0; k < inf.size(); ++k) {
      out.joints[v][k] = static_cast<uint16_t>(inf[k].second);
      out.weights[v][k] = static_cast<float>(inf[k].first / sum);
      out.weighted[inf[k].second] = 1;
    }
  }
  if (std::find(good.begin(), good.end(), 0) == good.end()) return out;

  // Rows with no usable weight: copy a neighbour's row.
  auto pd = read_accessor(doc, pos_acc, ws.path + "/attributes/POSITION");
  if (!pd) return Error{pd.error()};
  std::vector<Eigen::Vector3d> pos(nv);
  for (size_t v = 0; v < nv; ++v) pos[v] = Eigen::Vector3d(pd->at(v, 0), pd->at(v, 1), pd->at(v, 2));
  auto adjacent = primitive_adjacency(ws, nv);
  if (!adjacent) return Error{adjacent.error()};
  const std::vector<int> source = repair_sources(good, pos, *adjacent, out.by_edges, out.by_distance);
  const int fallback = node_skin_joint(doc, node_index, skin);
  for (size_t v = 0; v < nv; ++v) {
    if (good[v]) continue;
    ++out.renormalised;
    if (source[v] >= 0) {
      out.joints[v] = out.joints[source[v]];
      out.weights[v] = out.weights[source[v]];
    } else {
      out.joints[v][0] = static_cast<uint16_t>(fallback);
      out.weights[v][0] = 1.0f;
      out.weighted[fallback] = 1;
      ++out.to_node_joint;
    }
  }
  return out;
}

Status read_skin_weights(const PrimitiveSource& src, Rig& rig, MeshCounters& counters,
                         PrimitiveVertices& out) {
  auto rows = read_skin_weight_rows(src.doc, src.node_index, src.primitive_index);
  if (!rows) return Error{rows.error()};
  const tinygltf::Skin& skin = src.doc.model.skins[src.node().skin];
  auto rig_joint = [&](int skin_joint) { return src.frames.node_joint[skin.joints[skin_joint]]; };
  for (size_t k = 0; k < rows->weighted.size(); ++k)
    if (rows->weighted[k]) rig.skeleton.deforming[rig_joint(static_cast<int>(k))] = 1;
  out.joints.assign(src.vertex_count, JointRow{});
  out.weights.assign(src.vertex_count, WeightRow{});
  for (size_t v = 0; v < src.vertex_count; ++v)
    for (int k = 0; k < kMaxInfluences; ++k) {
      out.weights[v][k] = rows->weights[v][k];
      out.joints[v][k] =
          rows->weights[v][k] > 0.0f ? static_cast<uint16_t>(rig_joint(rows->joints[v][k])) : 0;
    }
  rig.report.renormalised_weights += rows->renormalised;
  counters.extra_influences += rows->extra_influences;
  counters.partial_nan_weights += rows->partial_nan;
  counters.weights_by_edges += rows->by_edges;
  counters.weights_by_distance += rows->by_distance;
  counters.weights_to_node_joint += rows->to_node_joint;
  return {};
}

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
