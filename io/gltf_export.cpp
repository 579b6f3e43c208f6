#include "io/gltf_export.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/rig/forward_kinematics.h"
#include "io/gltf_write.h"

namespace tangible::io {
namespace {

using nlohmann::json;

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
  }
  for (size_t c = 0; c < rig.clips.size() && options.write_clips; ++c) {
    const Clip& clip = rig.clips[c];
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

// Writes one primitive per part (vertex subset), returns the glTF primitives array.
json write_mesh(const SkinnedMesh& m, GltfBuilder& w, json& materials) {
  std::vector<MeshPart> parts = m.parts;
  if (parts.empty()) parts.push_back(MeshPart{"mesh", 0, static_cast<uint32_t>(m.indices.size())});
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
    primitives.push_back({{"attributes", attributes},
                          {"indices", indices},
                          {"material", static_cast<int>(materials.size()) - 1},
                          {"mode", 4}});
  }
  return primitives;
}

json write_animation(const Clip& clip, const std::vector<int>& joint_node, GltfBuilder& w,
                     std::map<std::vector<float>, int>& time_accessors) {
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
  return {{"name", clip.name}, {"channels", channels}, {"samplers", samplers}};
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
    json materials = json::array();
    json primitives = write_mesh(rig.mesh, w, materials);
    doc["meshes"] = json::array({{{"name", "body"}, {"primitives", primitives}}});
    doc["materials"] = materials;
    nodes.push_back({{"name", "body"}, {"mesh", 0}, {"skin", 0}});
    scene_nodes.push_back(static_cast<int>(nodes.size()) - 1);
  }
  if (options.write_clips) {
    json animations = json::array();
    std::map<std::vector<float>, int> time_accessors;
    for (const Clip& clip : rig.clips)
      if (!clip.tracks.empty()) animations.push_back(write_animation(clip, joint_node, w, time_accessors));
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
