#include "io/gltf_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "io/gltf_accessor.h"

namespace tangible::io {
namespace {

// Weights whose sum is off 1 by more than this are counted as renormalised (float round-off in exporters
// stays near 1e-7; the non-normalised files of the corpus are off by 1e-2 or more). All are renormalised.
constexpr double kWeightSumTolerance = 1e-4;

struct MeshBuilder {
  std::vector<Eigen::Vector3f> positions, normals;
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;
  std::vector<std::array<float, kMaxInfluences>> weights;
  std::vector<uint32_t> indices;
  std::vector<MeshPart> parts;
};

struct Counters {
  int skipped_primitives = 0;  // points and lines
  int morph_primitives = 0;
  int zero_weight_vertices = 0;
  int extra_influences = 0;    // vertices with more than kMaxInfluences non-zero weights
};

std::string name_or(const std::string& name, const std::string& fallback) { return name.empty() ? fallback : name; }

// Triangle list (local vertex numbers) of a primitive, from its elements (indices or 0..n-1).
std::vector<uint32_t> triangulate(const std::vector<uint32_t>& e, int mode) {
  std::vector<uint32_t> tri;
  const size_t n = e.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    tri.assign(e.begin(), e.begin() + (n / 3) * 3);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 0; i + 2 < n; ++i) {  // glTF: {v_i, v_(i+1+i%2), v_(i+2-i%2)}
      tri.insert(tri.end(), {e[i], e[i + 1 + i % 2], e[i + 2 - i % 2]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 0; i + 2 < n; ++i) tri.insert(tri.end(), {e[i + 1], e[i + 2], e[0]});
  }
  return tri;
}

Status read_primitive(const GltfDocument& doc, const GltfRigFrames& frames, const ImportOptions& options,
                      int node_index, int prim_index, int rigid_joint, Rig& rig, MeshBuilder& mb, Counters& counters) {
  const auto& m = doc.model;
  const std::string& file = doc.filename;
  const tinygltf::Node& node = m.nodes[node_index];
  const tinygltf::Mesh& mesh = m.meshes[node.mesh];
  const tinygltf::Primitive& prim = mesh.primitives[prim_index];
  const std::string pw = "meshes/" + std::to_string(node.mesh) + "/primitives/" + std::to_string(prim_index);
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    ++counters.skipped_primitives;
    return {};
  }
  if (!prim.targets.empty()) ++counters.morph_primitives;
  auto attribute = [&](const std::string& name) {
    auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  const int pos_acc = attribute("POSITION");
  if (pos_acc < 0) return Error{file + ": " + pw + ": has no POSITION attribute"};
  const std::string pos_user = pw + "/attributes/POSITION";
  if (Status st = check_accessor_format(doc, pos_acc, pos_user, {TINYGLTF_TYPE_VEC3},
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
      !st)
    return st;
  const size_t nv = m.accessors[pos_acc].count;
  auto same_count = [&](int acc, const std::string& user) -> Status {
    if (m.accessors[acc].count != nv)
      return Error{file + ": " + accessor_name(acc, user) + ": has " + std::to_string(m.accessors[acc].count) +
                   " elements but POSITION has " + std::to_string(nv)};
    return {};
  };

  // Skin weights (also when the mesh itself is not wanted: they decide which joints deform).
  const bool skinned = rigid_joint < 0;
  std::vector<std::array<uint16_t, kMaxInfluences>> vj(nv);
  std::vector<std::array<float, kMaxInfluences>> vw(nv);
  if (skinned) {
    const tinygltf::Skin& skin = m.skins[node.skin];
    const size_t skin_joints = skin.joints.size();
    std::vector<std::vector<std::pair<float, int>>> influences(nv);
    int sets = 0;
    for (int set = 0;; ++set) {
      const int ja = attribute("JOINTS_" + std::to_string(set));
      const int wa = attribute("WEIGHTS_" + std::to_string(set));
      if (ja < 0 && wa < 0) break;
      const std::string juser = pw + "/attributes/JOINTS_" + std::to_string(set);
      const std::string wuser = pw + "/attributes/WEIGHTS_" + std::to_string(set);
      if (ja < 0 || wa < 0)
        return Error{file + ": " + pw + ": has " + (ja < 0 ? "WEIGHTS_" : "JOINTS_") + std::to_string(set) +
                     " without " + (ja < 0 ? "JOINTS_" : "WEIGHTS_") + std::to_string(set)};
      if (Status st = check_accessor_format(doc, ja, juser, {TINYGLTF_TYPE_VEC4},
                                            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
          !st)
        return st;
      if (m.accessors[ja].normalized) return Error{file + ": " + accessor_name(ja, juser) + ": joint indices must not be normalized"};
      if (Status st = check_accessor_format(doc, wa, wuser, {TINYGLTF_TYPE_VEC4},
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
          !st)
        return st;
      if (Status st = same_count(ja, juser); !st) return st;
      if (Status st = same_count(wa, wuser); !st) return st;
      auto jd = read_accessor(doc, ja, juser);
      if (!jd) return Error{jd.error()};
      auto wd = read_accessor(doc, wa, wuser);
      if (!wd) return Error{wd.error()};
      for (size_t v = 0; v < nv; ++v)
        for (int c = 0; c < 4; ++c) {
          const double w = wd->at(v, c);
          if (!(w > 0.0)) continue;  // zero (and negative) weights are unused, whatever their joint index
          const double k = jd->at(v, c);
          if (k >= double(skin_joints))
            return Error{file + ": " + accessor_name(ja, juser) + ": joint index " + std::to_string(uint64_t(k)) +
                         " at vertex " + std::to_string(v) + " is out of range for skins/" + std::to_string(node.skin) +
                         " (" + std::to_string(skin_joints) + " joints)"};
          const int joint = frames.node_joint[skin.joints[size_t(k)]];
          rig.skeleton.deforming[joint] = 1;
          influences[v].push_back({static_cast<float>(w), joint});
        }
      ++sets;
    }
    if (sets == 0)
      return Error{file + ": " + pw + ": nodes/" + std::to_string(node_index) +
                   " has a skin but the primitive has no JOINTS_0 / WEIGHTS_0"};
    for (size_t v = 0; v < nv; ++v) {
      auto& inf = influences[v];
      vj[v].fill(0);
      vw[v].fill(0.0f);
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
        vj[v][0] = static_cast<uint16_t>(frames.node_joint[skin.joints[0]]);
        vw[v][0] = 1.0f;
        ++counters.zero_weight_vertices;
        ++rig.report.renormalised_weights;
        continue;
      }
      if (std::abs(sum - 1.0) > kWeightSumTolerance) ++rig.report.renormalised_weights;
      for (size_t k = 0; k < inf.size(); ++k) {
        vj[v][k] = static_cast<uint16_t>(inf[k].second);
        vw[v][k] = static_cast<float>(inf[k].first / sum);
      }
    }
  } else {
    for (size_t v = 0; v < nv; ++v) {
      vj[v].fill(0);
      vw[v].fill(0.0f);
      vj[v][0] = static_cast<uint16_t>(rigid_joint);
      vw[v][0] = 1.0f;
    }
    rig.report.rigid_mesh_vertices += static_cast<int>(nv);
  }
  if (!options.load_mesh) return {};

  // Elements and triangles.
  std::vector<uint32_t> elements;
  if (prim.indices >= 0) {
    const std::string iuser = pw + "/indices";
    if (Status st = check_accessor_format(doc, prim.indices, iuser, {TINYGLTF_TYPE_SCALAR},
                                          {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        !st)
      return st;
    auto id = read_accessor(doc, prim.indices, iuser);
    if (!id) return Error{id.error()};
    elements.resize(id->count);
    for (size_t k = 0; k < id->count; ++k) {
      const double i = id->values[k];
      if (i >= double(nv))
        return Error{file + ": " + iuser + ": index " + std::to_string(uint64_t(i)) + " at element " + std::to_string(k) +
                     " is out of range (the primitive has " + std::to_string(nv) + " vertices)"};
      elements[k] = static_cast<uint32_t>(i);
    }
  } else {
    elements.resize(nv);
    for (size_t k = 0; k < nv; ++k) elements[k] = static_cast<uint32_t>(k);
  }
  std::vector<uint32_t> tri = triangulate(elements, mode);

  // Placement: skinned vertices by the skin space C, rigid ones by the node's bind world matrix.
  const Eigen::Matrix4d place = skinned ? frames.skin_space[node.skin] : frames.bind_world[node_index];
  const Eigen::Matrix3d linear = place.block<3, 3>(0, 0);
  const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
  if (linear.determinant() < 0)  // a mirroring placement flips the winding; keep front faces front
    for (size_t t = 0; t + 2 < tri.size(); t += 3) std::swap(tri[t + 1], tri[t + 2]);

  auto pd = read_accessor(doc, pos_acc, pos_user);
  if (!pd) return Error{pd.error()};
  const size_t base = mb.positions.size();
  if (base + nv > size_t(0xffffffffu)) return Error{file + ": too many vertices"};
  for (size_t v = 0; v < nv; ++v) {
    const Eigen::Vector3d p(pd->at(v, 0), pd->at(v, 1), pd->at(v, 2));
    mb.positions.push_back((linear * p + place.block<3, 1>(0, 3)).cast<float>());
  }
  bool need_computed = true;
  std::vector<Eigen::Vector3f> normals(nv, Eigen::Vector3f::Zero());
  if (const int na = attribute("NORMAL"); na >= 0) {
    const std::string nuser = pw + "/attributes/NORMAL";
    if (Status st = check_accessor_format(doc, na, nuser, {TINYGLTF_TYPE_VEC3},
                                          {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                           TINYGLTF_COMPONENT_TYPE_SHORT});
        !st)
      return st;
    if (Status st = same_count(na, nuser); !st) return st;
    auto nd = read_accessor(doc, na, nuser);
    if (!nd) return Error{nd.error()};
    need_computed = false;
    for (size_t v = 0; v < nv; ++v) {
      const Eigen::Vector3d n = normal_matrix * Eigen::Vector3d(nd->at(v, 0), nd->at(v, 1), nd->at(v, 2));
      if (n.norm() > 1e-12) normals[v] = n.normalized().cast<float>();
      else need_computed = true;  // degenerate normals are replaced by computed ones below
    }
  }
  if (need_computed) {
    std::vector<Eigen::Vector3d> acc(nv, Eigen::Vector3d::Zero());
    for (size_t t = 0; t + 2 < tri.size(); t += 3) {
      const Eigen::Vector3d a = mb.positions[base + tri[t]].cast<double>();
      const Eigen::Vector3d b = mb.positions[base + tri[t + 1]].cast<double>();
      const Eigen::Vector3d c = mb.positions[base + tri[t + 2]].cast<double>();
      const Eigen::Vector3d f = (b - a).cross(c - a);  // area-weighted
      for (int k = 0; k < 3; ++k) acc[tri[t + k]] += f;
    }
    for (size_t v = 0; v < nv; ++v) {
      if (normals[v].squaredNorm() > 0.0f) continue;
      normals[v] = acc[v].norm() > 1e-20 ? acc[v].normalized().cast<float>() : Eigen::Vector3f(0, 1, 0);
      ++rig.report.computed_normals;
    }
  }
  mb.normals.insert(mb.normals.end(), normals.begin(), normals.end());
  mb.joints.insert(mb.joints.end(), vj.begin(), vj.end());
  mb.weights.insert(mb.weights.end(), vw.begin(), vw.end());

  MeshPart part;
  part.name = name_or(mesh.name, "mesh" + std::to_string(node.mesh));
  if (prim.material >= 0 && prim.material < static_cast<int>(m.materials.size())) {
    const tinygltf::Material& mat = m.materials[prim.material];
    if (!mat.name.empty()) part.name += " / " + mat.name;
    const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) part.base_color = Eigen::Vector4f(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
  }
  part.first_index = static_cast<uint32_t>(mb.indices.size());
  part.index_count = static_cast<uint32_t>(tri.size());
  for (uint32_t i : tri) mb.indices.push_back(static_cast<uint32_t>(base + i));
  mb.parts.push_back(part);
  return {};
}

}  // namespace

Status import_gltf_meshes(const GltfDocument& doc, const GltfRigFrames& frames, const ImportOptions& options, Rig& rig) {
  const auto& m = doc.model;
  MeshBuilder mb;
  Counters counters;
  int detached = 0;
  for (int n = 0; n < static_cast<int>(m.nodes.size()); ++n) {
    const tinygltf::Node& node = m.nodes[n];
    if (node.mesh < 0) continue;
    int rigid_joint = -1;
    if (node.skin < 0) {
      int a = n;
      while (a >= 0 && frames.node_joint[a] < 0) a = doc.parent[a];
      if (a < 0) {
        ++detached;  // a static prop not attached to the skeleton
        continue;
      }
      rigid_joint = frames.node_joint[a];
      rig.skeleton.deforming[rigid_joint] = 1;
    }
    for (int p = 0; p < static_cast<int>(m.meshes[node.mesh].primitives.size()); ++p)
      if (Status st = read_primitive(doc, frames, options, n, p, rigid_joint, rig, mb, counters); !st) return st;
  }
  ImportReport& report = rig.report;
  if (detached)
    report.notes.push_back(std::to_string(detached) + " mesh node(s) are attached to no joint and are left out");
  if (counters.skipped_primitives)
    report.notes.push_back(std::to_string(counters.skipped_primitives) + " point/line primitive(s) are left out");
  if (counters.morph_primitives)
    report.notes.push_back(std::to_string(counters.morph_primitives) + " primitive(s) have morph targets, which are ignored");
  if (counters.zero_weight_vertices)
    report.notes.push_back(std::to_string(counters.zero_weight_vertices) +
                           " skinned vertices have no weight; they follow their skin's first joint");
  if (counters.extra_influences)
    report.notes.push_back(std::to_string(counters.extra_influences) + " vertices have more than " +
                           std::to_string(kMaxInfluences) + " influences; the largest are kept");

  SkinnedMesh& out = rig.mesh;
  const Eigen::Index nv = static_cast<Eigen::Index>(mb.positions.size());
  out.positions.resize(nv, 3);
  out.normals.resize(nv, 3);
  out.joints.resize(nv, kMaxInfluences);
  out.weights.resize(nv, kMaxInfluences);
  for (Eigen::Index v = 0; v < nv; ++v) {
    out.positions.row(v) = mb.positions[v].transpose();
    out.normals.row(v) = mb.normals[v].transpose();
    for (int k = 0; k < kMaxInfluences; ++k) {
      out.joints(v, k) = mb.joints[v][k];
      out.weights(v, k) = mb.weights[v][k];
    }
  }
  out.indices = std::move(mb.indices);
  out.parts = std::move(mb.parts);
  return {};
}

}  // namespace tangible::io
