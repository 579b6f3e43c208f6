#include "io/gltf_export.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "core/rig/forward_kinematics.h"
#include "io/gltf_write.h"

namespace tangible::io {
namespace {

using nlohmann::json;

// #V: the morph group of each vertex, -1 outside every group.
std::vector<int> vertex_groups(const SkinnedMesh& m) {
  std::vector<int> out(m.vertex_count(), -1);
  for (size_t g = 0; g < m.morphs.size(); ++g)
    for (int v = m.morphs[g].first_vertex; v < m.morphs[g].first_vertex + m.morphs[g].vertex_count; ++v)
      out[v] = static_cast<int>(g);
  return out;
}

// The morph group a part's triangles use (-1: none), or -2 when they use two groups.
int part_group(const SkinnedMesh& m, const MeshPart& part, const std::vector<int>& groups_of) {
  int group = -1;
  for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i) {
    const int g = groups_of[m.indices[i]];
    if (g < 0 || g == group) continue;
    if (group >= 0) return -2;
    group = g;
  }
  return group;
}

// The parts as check_rig and write_mesh see them: the mesh's, or one over all triangles when it has none.
std::vector<MeshPart> parts_or_all(const SkinnedMesh& m) {
  std::vector<MeshPart> parts = m.parts;
  if (parts.empty()) parts.push_back(MeshPart{"mesh", 0, static_cast<uint32_t>(m.indices.size())});
  return parts;
}

// Morph groups: ranges in order without overlap, every target's deltas #n rows and finite, default weights
// #T or none, names unique in the group, and every group used by exactly the parts that write it.
template <class Fail>
Status check_morphs(const SkinnedMesh& m, const Fail& fail) {
  const int nv = m.vertex_count();
  int end = 0;
  for (size_t g = 0; g < m.morphs.size(); ++g) {
    const MorphGroup& group = m.morphs[g];
    const std::string where = "mesh: morphs/" + std::to_string(g) + " (" + group.name + ")";
    if (group.first_vertex < end || group.vertex_count <= 0 || group.first_vertex + group.vertex_count > nv)
      return fail(where + ": vertices " + std::to_string(group.first_vertex) + " + " +
                  std::to_string(group.vertex_count) + " are empty, outside the " + std::to_string(nv) +
                  " vertices or overlap the previous group");
    end = group.first_vertex + group.vertex_count;
    if (group.targets.empty()) return fail(where + ": has no target");
    if (!group.default_weights.empty() && group.default_weights.size() != group.targets.size())
      return fail(where + ": " + std::to_string(group.default_weights.size()) + " default weights for " +
                  std::to_string(group.targets.size()) + " targets");
    for (float w : group.default_weights)
      if (!std::isfinite(w)) return fail(where + ": a default weight is not finite");
    std::set<std::string> names;
    for (size_t k = 0; k < group.targets.size(); ++k) {
      const MorphTarget& t = group.targets[k];
      const std::string tw = where + " targets/" + std::to_string(k) + " (" + t.name + ")";
      if (t.position_deltas.rows() != group.vertex_count ||
          (t.normal_deltas.rows() != 0 && t.normal_deltas.rows() != group.vertex_count))
        return fail(tw + ": " + std::to_string(t.position_deltas.rows()) + " position and " +
                    std::to_string(t.normal_deltas.rows()) + " normal delta rows for " +
                    std::to_string(group.vertex_count) + " vertices");
      if (!t.position_deltas.allFinite() || !t.normal_deltas.allFinite()) return fail(tw + ": a delta is not finite");
      if (!names.insert(t.name).second) return fail(tw + ": the name is used twice");
    }
  }
  if (m.morphs.empty()) return {};
  const std::vector<int> groups_of = vertex_groups(m);
  std::vector<uint8_t> used(m.morphs.size(), 0);
  const std::vector<MeshPart> parts = parts_or_all(m);
  for (size_t p = 0; p < parts.size(); ++p) {
    const int g = part_group(m, parts[p], groups_of);
    if (g == -2)
      return fail("mesh: parts/" + std::to_string(p) + " (" + parts[p].name +
                  "): its triangles use two morph groups (a glTF primitive has the targets of one mesh)");
    if (g >= 0) used[g] = 1;
  }
  for (size_t g = 0; g < m.morphs.size(); ++g)
    if (!used[g])
      return fail("mesh: morphs/" + std::to_string(g) + " (" + m.morphs[g].name + "): no triangle uses its vertices");
  return {};
}

// Checks what glTF cannot hold or what would make an invalid file.
Status check_rig(const Rig& rig, const std::string& name, const ExportOptions& options) {
  const Skeleton& s = rig.skeleton;
  const int nj = s.joint_count();
  auto fail = [&](const std::string& what) { return Error{name + ": " + what}; };
  if (s.names.size() != s.parents.size() || s.bind_local.size() != s.parents.size() ||
      s.default_local.size() != s.parents.size() || s.root_parent_world.size() != s.parents.size())
    return fail("skeleton: names, parents, bind_local, default_local and root_parent_world differ in size");
  for (int j = 0; j < nj; ++j)
    if (s.parents[j] >= j || s.parents[j] < -1)
      return fail("skeleton joint " + std::to_string(j) + " (" + s.names[j] + "): parent " +
                  std::to_string(s.parents[j]) + " does not come before it");
  if (options.write_mesh && rig.mesh.vertex_count() > 0) {
    const SkinnedMesh& m = rig.mesh;
    const Eigen::Index nv = m.positions.rows();
    if ((m.normals.rows() != 0 && m.normals.rows() != nv) || m.joints.rows() != nv || m.weights.rows() != nv)
      return fail("mesh: positions, normals, joints and weights differ in row count");
    if (nj == 0) return fail("mesh: a skinned mesh needs at least one joint");
    for (size_t i = 0; i < m.indices.size(); ++i)
      if (m.indices[i] >= static_cast<uint32_t>(nv))
        return fail("mesh: index " + std::to_string(i) + " reaches vertex " + std::to_string(m.indices[i]) +
                    " but the mesh has " + std::to_string(nv) + " vertices");
    for (Eigen::Index v = 0; v < nv; ++v) {
      double sum = 0;
      for (int k = 0; k < kMaxInfluences; ++k) {
        if (m.weights(v, k) < 0) return fail("mesh: vertex " + std::to_string(v) + " has a negative weight");
        if (m.weights(v, k) > 0 && m.joints(v, k) >= nj)
          return fail("mesh: vertex " + std::to_string(v) + " uses joint " + std::to_string(m.joints(v, k)) +
                      " of " + std::to_string(nj));
        sum += m.weights(v, k);
      }
      if (sum <= 0) return fail("mesh: vertex " + std::to_string(v) + " has no skin weight");
    }
    for (size_t p = 0; p < m.parts.size(); ++p)
      if (m.parts[p].index_count % 3 != 0 ||
          size_t(m.parts[p].first_index) + m.parts[p].index_count > m.indices.size())
        return fail("mesh: parts/" + std::to_string(p) + " (" + m.parts[p].name +
                    "): index range outside the mesh");
    if (Status st = check_morphs(m, fail); !st) return st;
  }
  for (size_t c = 0; c < rig.clips.size() && options.write_clips; ++c) {
    const Clip& clip = rig.clips[c];
    for (size_t t = 0; t < clip.weight_tracks.size(); ++t) {
      const WeightTrack& tr = clip.weight_tracks[t];
      const std::string where =
          "clips/" + std::to_string(c) + " (" + clip.name + ") weight_tracks/" + std::to_string(t);
      const auto& groups = rig.mesh.morphs;
      if (tr.group < 0 || tr.group >= static_cast<int>(groups.size()))
        return fail(where + ": morph group " + std::to_string(tr.group) + " out of range (the mesh has " +
                    std::to_string(groups.size()) + ")");
      if (tr.times.empty()) return fail(where + ": no keys");
      const size_t per_key = (tr.interpolation == Interpolation::kCubicSpline ? 3 : 1) * groups[tr.group].targets.size();
      if (tr.values.size() != per_key * tr.times.size())
        return fail(where + ": " + std::to_string(tr.values.size()) + " values for " + std::to_string(tr.times.size()) +
                    " keys of " + std::to_string(groups[tr.group].targets.size()) + " targets");
      for (size_t k = 0; k < tr.times.size(); ++k) {
        if (!std::isfinite(tr.times[k]) || tr.times[k] < 0)
          return fail(where + ": bad time at key " + std::to_string(k));
        if (k > 0 && !(static_cast<float>(tr.times[k]) > static_cast<float>(tr.times[k - 1])))
          return fail(where + ": times are not strictly increasing at key " + std::to_string(k));
      }
      for (size_t i = 0; i < tr.values.size(); ++i)
        if (!std::isfinite(tr.values[i])) return fail(where + ": value " + std::to_string(i) + " is not finite");
    }
    for (size_t t = 0; t < clip.tracks.size(); ++t) {
      const Track& tr = clip.tracks[t];
      const std::string where =
          "clips/" + std::to_string(c) + " (" + clip.name + ") tracks/" + std::to_string(t);
      if (tr.joint < 0 || tr.joint >= nj)
        return fail(where + ": joint " + std::to_string(tr.joint) + " out of range");
      if (tr.times.empty()) return fail(where + ": no keys");
      const size_t per_key = tr.interpolation == Interpolation::kCubicSpline ? 3 : 1;
      if (tr.values.size() != per_key * tr.times.size())
        return fail(where + ": " + std::to_string(tr.values.size()) + " values for " +
                    std::to_string(tr.times.size()) + " keys");
      for (size_t k = 0; k < tr.times.size(); ++k) {
        if (!std::isfinite(tr.times[k]) || tr.times[k] < 0)
          return fail(where + ": bad time at key " + std::to_string(k));
        if (k > 0 && !(static_cast<float>(tr.times[k]) > static_cast<float>(tr.times[k - 1])))
          return fail(where + ": times are not strictly increasing at key " + std::to_string(k));
      }
    }
  }
  return {};
}

json trs_json(const Trs& t, json node) {
  if (!t.translation.isZero(0))
    node["translation"] = {t.translation.x(), t.translation.y(), t.translation.z()};
  const Eigen::Quaterniond q = t.rotation.normalized();
  if (q.vec().norm() > 0) node["rotation"] = {q.x(), q.y(), q.z(), q.w()};
  if (!t.scale.isOnes(0)) node["scale"] = {t.scale.x(), t.scale.y(), t.scale.z()};
  return node;
}

json matrix_json(const Eigen::Matrix4d& m) {
  json a = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m(r, c));  // column-major
  return a;
}

// The morph targets of one primitive: per target a POSITION delta accessor (with min/max, which the
// validator requires) and a NORMAL one when the target has normal deltas and the mesh normals. `used`: the
// primitive's vertices (rig numbers); those outside the group get zero deltas.
json write_targets(const SkinnedMesh& m, const MorphGroup& group, const std::vector<uint32_t>& used, GltfBuilder& w) {
  json targets = json::array();
  for (const MorphTarget& t : group.targets) {
    const bool normals = t.normal_deltas.rows() > 0 && m.normals.rows() > 0;
    std::vector<float> dp, dn;
    for (uint32_t v : used) {
      const int i = static_cast<int>(v) - group.first_vertex;
      const bool inside = i >= 0 && i < group.vertex_count;
      for (int c = 0; c < 3; ++c) {
        dp.push_back(inside ? t.position_deltas(i, c) : 0.0f);
        if (normals) dn.push_back(inside ? t.normal_deltas(i, c) : 0.0f);
      }
    }
    json target;
    target["POSITION"] = w.add_float_accessor(dp, 3, kGltfArrayBuffer, true);
    if (normals) target["NORMAL"] = w.add_float_accessor(dn, 3, kGltfArrayBuffer, false);
    targets.push_back(target);
  }
  return targets;
}

// Writes one primitive per part (vertex subset), with `group`'s targets when it is not null; returns the
// glTF primitives array.
json write_mesh(const SkinnedMesh& m, const std::vector<MeshPart>& parts, const MorphGroup* group, GltfBuilder& w,
                json& materials) {
  int sets = 1;
  for (Eigen::Index v = 0; v < m.weights.rows() && sets == 1; ++v)
    for (int k = 4; k < kMaxInfluences; ++k)
      if (m.weights(v, k) > 0) sets = 2;
  const bool byte_joints = m.joints.size() == 0 || m.joints.maxCoeff() < 256;
  json primitives = json::array();
  for (const MeshPart& part : parts) {
    if (part.index_count == 0) continue;
    // Vertices of this part, ascending.
    std::vector<uint32_t> used(m.indices.begin() + part.first_index,
                               m.indices.begin() + part.first_index + part.index_count);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::map<uint32_t, uint32_t> remap;
    for (size_t i = 0; i < used.size(); ++i) remap[used[i]] = static_cast<uint32_t>(i);

    std::vector<float> pos, nrm;
    for (uint32_t v : used) {
      for (int c = 0; c < 3; ++c) pos.push_back(m.positions(v, c));
      if (m.normals.rows() > 0) {
        Eigen::Vector3f n = m.normals.row(v).transpose();
        const float len = n.norm();
        n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f(0, 1, 0);
        for (int c = 0; c < 3; ++c) nrm.push_back(n[c]);
      }
    }
    json attributes;
    attributes["POSITION"] = w.add_float_accessor(pos, 3, kGltfArrayBuffer, true);
    if (!nrm.empty()) attributes["NORMAL"] = w.add_float_accessor(nrm, 3, kGltfArrayBuffer, false);
    for (int set = 0; set < sets; ++set) {
      std::vector<uint8_t> j8;
      std::vector<uint16_t> j16;
      std::vector<float> wt;
      for (uint32_t v : used) {
        // Normalise over all influences in double, then make the float sum exact on the largest weight.
        double total = 0;
        for (int k = 0; k < kMaxInfluences; ++k) total += m.weights(v, k);
        float rest = 0;
        int largest = set * 4;
        for (int k = set * 4; k < set * 4 + 4; ++k) {
          const float x = static_cast<float>(m.weights(v, k) / total);
          wt.push_back(x);
          if (x > m.weights(v, largest) / total) largest = k;
          const uint16_t joint = x > 0 ? m.joints(v, k) : 0;
          if (byte_joints)
            j8.push_back(static_cast<uint8_t>(joint));
          else
            j16.push_back(joint);
        }
        if (sets == 1) {
          for (int k = 0; k < 4; ++k)
            if (k != largest) rest += wt[wt.size() - 4 + k];
          wt[wt.size() - 4 + largest] = 1.0f - rest;
        }
      }
      const std::string s = std::to_string(set);
      attributes["JOINTS_" + s] = byte_joints
                                      ? w.add_integer_accessor(j8, 4, kGltfUnsignedByte, kGltfArrayBuffer)
                                      : w.add_integer_accessor(j16, 4, kGltfUnsignedShort, kGltfArrayBuffer);
      attributes["WEIGHTS_" + s] = w.add_float_accessor(wt, 4, kGltfArrayBuffer, false);
    }
    int indices;
    if (used.size() <= 65535) {
      std::vector<uint16_t> idx;
      for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i)
        idx.push_back(static_cast<uint16_t>(remap[m.indices[i]]));
      indices = w.add_integer_accessor(idx, 1, kGltfUnsignedShort, kGltfElementArrayBuffer);
    } else {
      std::vector<uint32_t> idx;
      for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i)
        idx.push_back(remap[m.indices[i]]);
      indices = w.add_integer_accessor(idx, 1, kGltfUnsignedInt, kGltfElementArrayBuffer);
    }
    const Eigen::Vector4f c = part.base_color;
    materials.push_back({{"name", part.name},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {c[0], c[1], c[2], c[3]}},
                           {"metallicFactor", 0.0},
                           {"roughnessFactor", 0.8}}}});
    json primitive = {{"attributes", attributes},
                      {"indices", indices},
                      {"material", static_cast<int>(materials.size()) - 1},
                      {"mode", 4}};
    if (group) primitive["targets"] = write_targets(m, *group, used, w);
    primitives.push_back(primitive);
  }
  return primitives;
}

// `group_node`: #groups node of each morph group's mesh, empty when no mesh is written.
json write_animation(const Clip& clip, const std::vector<int>& joint_node, const std::vector<int>& group_node,
                     GltfBuilder& w, std::map<std::vector<float>, int>& time_accessors) {
  json channels = json::array(), samplers = json::array();
  for (const Track& tr : clip.tracks) {
    std::vector<float> times(tr.times.begin(), tr.times.end());
    auto found = time_accessors.find(times);
    const int input = found != time_accessors.end() ? found->second : w.add_float_accessor(times, 1, 0, true);
    time_accessors[times] = input;
    const bool cubic = tr.interpolation == Interpolation::kCubicSpline;
    const bool rotation = tr.path == TrackPath::kRotation;
    const int width = rotation ? 4 : 3;
    std::vector<float> out;
    Eigen::Vector4d previous(0, 0, 0, 1);
    const size_t per_key = cubic ? 3 : 1;
    for (size_t k = 0; k < tr.times.size(); ++k) {
      double sign = 1;
      if (rotation) {
        const Eigen::Vector4d q = tr.values[k * per_key + (cubic ? 1 : 0)];
        sign = (k > 0 && q.dot(previous) < 0) ? -1 : 1;
        previous = sign * q.normalized();
      }
      for (size_t e = 0; e < per_key; ++e) {
        Eigen::Vector4d v = sign * tr.values[k * per_key + e];
        if (rotation && (!cubic || e == 1)) v.normalize();
        for (int c = 0; c < width; ++c) out.push_back(static_cast<float>(v[c]));
      }
    }
    const int output = w.add_float_accessor(out, width, 0, false);
    const char* path = rotation ? "rotation" : tr.path == TrackPath::kTranslation ? "translation" : "scale";
    const char* interp = cubic ? "CUBICSPLINE" : tr.interpolation == Interpolation::kStep ? "STEP" : "LINEAR";
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", interp}});
    channels.push_back({{"sampler", static_cast<int>(samplers.size()) - 1},
                        {"target", {{"node", joint_node[tr.joint]}, {"path", path}}}});
  }
  for (const WeightTrack& tr : clip.weight_tracks) {
    if (group_node.empty()) break;  // no mesh written: nothing to target
    std::vector<float> times(tr.times.begin(), tr.times.end());
    auto found = time_accessors.find(times);
    const int input = found != time_accessors.end() ? found->second : w.add_float_accessor(times, 1, 0, true);
    time_accessors[times] = input;
    const bool cubic = tr.interpolation == Interpolation::kCubicSpline;
    const char* interp = cubic ? "CUBICSPLINE" : tr.interpolation == Interpolation::kStep ? "STEP" : "LINEAR";
    samplers.push_back({{"input", input}, {"output", w.add_float_accessor(tr.values, 1, 0, false)},
                        {"interpolation", interp}});
    channels.push_back({{"sampler", static_cast<int>(samplers.size()) - 1},
                        {"target", {{"node", group_node[tr.group]}, {"path", "weights"}}}});
  }
  return {{"name", clip.name}, {"channels", channels}, {"samplers", samplers}};
}

// The glTF meshes the rig's mesh is written as: one per morph group (its parts, group order) and one per run
// of consecutive parts outside every group, ordered by the first vertex they use, so that import_gltf, which
// appends mesh nodes in node order, gives the vertices and groups back in the same order.
struct MeshBucket {
  int group = -1;  // into SkinnedMesh::morphs; -1: no targets
  std::vector<MeshPart> parts;
  uint32_t first_vertex = 0;  // the smallest vertex its parts use
};

std::vector<MeshBucket> mesh_buckets(const SkinnedMesh& m) {
  const std::vector<int> groups_of = vertex_groups(m);
  std::vector<MeshBucket> buckets;
  std::vector<int> bucket_of_group(m.morphs.size(), -1);
  for (const MeshPart& part : parts_or_all(m)) {
    if (part.index_count == 0) continue;
    const int g = part_group(m, part, groups_of);  // check_rig refused -2
    int b;
    if (g >= 0 && bucket_of_group[g] >= 0) {
      b = bucket_of_group[g];
    } else if (g < 0 && !buckets.empty() && buckets.back().group < 0) {
      b = static_cast<int>(buckets.size()) - 1;
    } else {
      b = static_cast<int>(buckets.size());
      buckets.push_back(MeshBucket{g, {}, std::numeric_limits<uint32_t>::max()});
      if (g >= 0) bucket_of_group[g] = b;
    }
    buckets[b].parts.push_back(part);
    for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i)
      buckets[b].first_vertex = std::min(buckets[b].first_vertex, m.indices[i]);
  }
  std::stable_sort(buckets.begin(), buckets.end(),
                   [](const MeshBucket& a, const MeshBucket& b) { return a.first_vertex < b.first_vertex; });
  return buckets;
}

}  // namespace

Result<GltfBuilder> build_rig_gltf(const Rig& rig, const std::string& name, const ExportOptions& options) {
  if (Status s = check_rig(rig, name, options); !s) return Error{s.error()};
  const Skeleton& s = rig.skeleton;
  const int nj = s.joint_count();
  GltfBuilder w;
  json& doc = w.doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", options.generator}};
  if (!options.copyright.empty()) doc["asset"]["copyright"] = options.copyright;

  // Joint nodes first (node j = joint j), then wrapper nodes for roots with a parent matrix, then the mesh.
  json nodes = json::array();
  std::vector<int> joint_node(nj);
  const auto children = s.children();
  for (int j = 0; j < nj; ++j) {
    joint_node[j] = j;
    json node = trs_json(s.default_local[j], {{"name", s.names[j]}});
    if (!children[j].empty()) node["children"] = children[j];
    nodes.push_back(node);
  }
  json scene_nodes = json::array();
  for (int j : s.roots()) {
    if (s.root_parent_world[j].isIdentity(0)) {
      scene_nodes.push_back(j);
    } else {
      nodes.push_back({{"name", s.names[j] + "_parent"},
                       {"matrix", matrix_json(s.root_parent_world[j])},
                       {"children", {j}}});
      scene_nodes.push_back(static_cast<int>(nodes.size()) - 1);
    }
  }
  const bool mesh = options.write_mesh && rig.mesh.vertex_count() > 0 && !rig.mesh.indices.empty();
  std::vector<int> group_node;  // #groups node of each morph group's mesh (empty: no mesh written)
  if (nj > 0 && mesh) {
    Matrix4dVector world;
    forward_kinematics(s, bind_pose(s), world);
    std::vector<float> ibm;
    for (int j = 0; j < nj; ++j) {
      const Eigen::Matrix4d inv = world[j].inverse();
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          ibm.push_back(static_cast<float>(r == 3 ? (c == 3 ? 1.0 : 0.0) : inv(r, c)));
    }
    const int ibm_accessor = w.add_float_accessor(ibm, 16, 0, false);
    json joints = json::array();
    for (int j = 0; j < nj; ++j) joints.push_back(joint_node[j]);
    doc["skins"] = json::array({{{"joints", joints}, {"inverseBindMatrices", ibm_accessor}}});
    json materials = json::array(), meshes = json::array();
    group_node.assign(rig.mesh.morphs.size(), -1);
    int plain = 0;  // meshes without targets so far: "body", "body_1", ...
    for (const MeshBucket& bucket : mesh_buckets(rig.mesh)) {
      const MorphGroup* group = bucket.group >= 0 ? &rig.mesh.morphs[bucket.group] : nullptr;
      std::string mesh_name = plain == 0 ? "body" : "body_" + std::to_string(plain);
      if (group) mesh_name = group->name.empty() ? "morph" + std::to_string(bucket.group) : group->name;
      else ++plain;
      json gltf_mesh = {{"name", mesh_name}, {"primitives", write_mesh(rig.mesh, bucket.parts, group, w, materials)}};
      if (group) {
        const std::vector<float> defaults = default_morph_weights({*group});
        gltf_mesh["weights"] = std::vector<double>(defaults.begin(), defaults.end());
        json names = json::array();
        for (const MorphTarget& t : group->targets) names.push_back(t.name);
        gltf_mesh["extras"] = {{"targetNames", names}};
        group_node[bucket.group] = static_cast<int>(nodes.size());
      }
      meshes.push_back(gltf_mesh);
      nodes.push_back({{"name", mesh_name}, {"mesh", static_cast<int>(meshes.size()) - 1}, {"skin", 0}});
      scene_nodes.push_back(static_cast<int>(nodes.size()) - 1);
    }
    doc["meshes"] = meshes;
    doc["materials"] = materials;
  }
  if (options.write_clips) {
    json animations = json::array();
    std::map<std::vector<float>, int> time_accessors;
    for (const Clip& clip : rig.clips)
      if (!clip.tracks.empty() || (!group_node.empty() && !clip.weight_tracks.empty()))
        animations.push_back(write_animation(clip, joint_node, group_node, w, time_accessors));
    if (!animations.empty()) doc["animations"] = animations;
  }
  if (!nodes.empty()) doc["nodes"] = nodes;
  doc["scenes"] = json::array({{{"nodes", scene_nodes}}});
  doc["scene"] = 0;
  return w;
}

Result<std::vector<uint8_t>> export_glb_bytes(const Rig& rig, const std::string& name,
                                              const ExportOptions& options) {
  auto built = build_rig_gltf(rig, name, options);
  if (!built) return Error{built.error()};
  return gltf_glb_bytes(*built, name);
}

Status export_gltf(const Rig& rig, const std::string& path, const ExportOptions& options) {
  auto built = build_rig_gltf(rig, std::filesystem::path(path).filename().string(), options);
  if (!built) return Error{built.error()};
  return write_gltf(*built, path);
}

}  // namespace tangible::io
