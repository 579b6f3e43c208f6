#include "io/gltf_mesh.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "io/gltf_material.h"
#include "io/gltf_primitive.h"
#include "io/gltf_primitive_look.h"
#include "io/gltf_primitive_morph.h"

namespace tangible::io {
namespace {

// The whole mesh, primitive after primitive (vertex numbers global).
struct MeshBuilder {
  std::vector<Eigen::Vector3f> positions, normals;
  std::vector<JointRow> joints;
  std::vector<WeightRow> weights;
  std::vector<uint32_t> indices;
  std::vector<MeshPart> parts;
  // Looks (io/gltf_material.h): per glTF material; per vertex, filled with defaults where a primitive has none.
  std::vector<GltfMaterial> materials;
  std::vector<Eigen::Vector2f> texcoords;
  std::vector<Eigen::Vector4f> colors;
  bool any_texcoords = false, any_colors = false;
  // The morph targets of the mesh node being read (one MorphGroup per mesh instance): the first of its
  // primitives that is read sets the target count; deltas are appended primitive after primitive, normal
  // deltas as zeros where a primitive gives a target none (morph_has_normals says whether any did).
  int morph_targets = -1;  // -1: no primitive read yet
  std::string morph_first_primitive;
  std::vector<std::vector<Eigen::Vector3f>> morph_positions, morph_normals;
  std::vector<uint8_t> morph_has_normals;
  std::vector<MorphGroup> morphs;
};

std::string name_or(const std::string& name, const std::string& fallback) {
  return name.empty() ? fallback : name;
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

}  // namespace

std::vector<uint32_t> triangulate_elements(const std::vector<uint32_t>& e, int mode) {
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

// POSITION exists and has a usable format; sets src.vertex_count.
Status check_positions(PrimitiveSource& src) {
  const int acc = src.attribute("POSITION");
  if (acc < 0) return src.error(src.path + ": has no POSITION attribute");
  if (Status st = check_accessor_format(
          src.doc, acc, src.attribute_path("POSITION"), {TINYGLTF_TYPE_VEC3},
          {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
           TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
      !st)
    return st;
  src.vertex_count = src.doc.model.accessors[acc].count;
  return {};
}

PrimitivePlacement primitive_placement(const PrimitiveSource& src) {
  const Eigen::Matrix4d place =
      src.skinned() ? src.frames.skin_space[src.node().skin] : src.frames.bind_world[src.node_index];
  PrimitivePlacement p;
  p.linear = place.block<3, 3>(0, 0);
  p.offset = place.block<3, 1>(0, 3);
  p.normal_matrix = p.linear.inverse().transpose();
  p.mirrors = p.linear.determinant() < 0;
  return p;
}

// Indices (or 0..n-1) in range, triangulated by the primitive's mode; a mirroring placement swaps the
// winding so that front faces stay front.
Status read_triangles(const PrimitiveSource& src, const PrimitivePlacement& place, PrimitiveVertices& out) {
  const tinygltf::Primitive& prim = src.primitive();
  const size_t nv = src.vertex_count;
  std::vector<uint32_t> elements;
  if (prim.indices >= 0) {
    const std::string iuser = src.path + "/indices";
    if (Status st = check_accessor_format(
            src.doc, prim.indices, iuser, {TINYGLTF_TYPE_SCALAR},
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        !st)
      return st;
    auto id = read_accessor(src.doc, prim.indices, iuser);
    if (!id) return Error{id.error()};
    elements.resize(id->count);
    for (size_t k = 0; k < id->count; ++k) {
      const double i = id->values[k];
      if (i >= double(nv))
        return src.error(iuser + ": index " + std::to_string(uint64_t(i)) + " at element " +
                         std::to_string(k) + " is out of range (the primitive has " + std::to_string(nv) +
                         " vertices)");
      elements[k] = static_cast<uint32_t>(i);
    }
  } else {
    elements.resize(nv);
    for (size_t k = 0; k < nv; ++k) elements[k] = static_cast<uint32_t>(k);
  }
  out.triangles = triangulate_elements(elements, src.mode);
  if (place.mirrors)
    for (size_t t = 0; t + 2 < out.triangles.size(); t += 3)
      std::swap(out.triangles[t + 1], out.triangles[t + 2]);
  return {};
}

Status read_positions(const PrimitiveSource& src, const PrimitivePlacement& place, PrimitiveVertices& out) {
  const std::string user = src.attribute_path("POSITION");
  auto pd = read_accessor(src.doc, src.attribute("POSITION"), user);
  if (!pd) return Error{pd.error()};
  out.positions.resize(src.vertex_count);
  for (size_t v = 0; v < src.vertex_count; ++v) {
    const Eigen::Vector3d p(pd->at(v, 0), pd->at(v, 1), pd->at(v, 2));
    out.positions[v] = (place.linear * p + place.offset).cast<float>();
  }
  return {};
}

namespace {

// Area-weighted vertex normals from out.triangles, for the vertices whose normal is still zero.
void fill_computed_normals(Rig& rig, PrimitiveVertices& out) {
  const size_t nv = out.positions.size();
  std::vector<Eigen::Vector3d> acc(nv, Eigen::Vector3d::Zero());
  const auto& tri = out.triangles;
  for (size_t t = 0; t + 2 < tri.size(); t += 3) {
    const Eigen::Vector3d a = out.positions[tri[t]].cast<double>();
    const Eigen::Vector3d b = out.positions[tri[t + 1]].cast<double>();
    const Eigen::Vector3d c = out.positions[tri[t + 2]].cast<double>();
    const Eigen::Vector3d f = (b - a).cross(c - a);  // area-weighted
    for (int k = 0; k < 3; ++k) acc[tri[t + k]] += f;
  }
  for (size_t v = 0; v < nv; ++v) {
    if (out.normals[v].squaredNorm() > 0.0f) continue;
    out.normals[v] = acc[v].norm() > 1e-20 ? acc[v].normalized().cast<float>() : Eigen::Vector3f(0, 1, 0);
    ++rig.report.computed_normals;
  }
}

}  // namespace

// NORMAL placed by the normal matrix; missing or degenerate normals computed from the triangles.
// Needs out.positions and out.triangles.
Status read_normals(const PrimitiveSource& src, const PrimitivePlacement& place, Rig& rig,
                    PrimitiveVertices& out) {
  const size_t nv = src.vertex_count;
  bool need_computed = true;
  out.normals.assign(nv, Eigen::Vector3f::Zero());
  if (const int na = src.attribute("NORMAL"); na >= 0) {
    const std::string nuser = src.attribute_path("NORMAL");
    if (Status st = check_accessor_format(
            src.doc, na, nuser, {TINYGLTF_TYPE_VEC3},
            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
        !st)
      return st;
    if (Status st = src.check_vertex_count(na, nuser); !st) return st;
    auto nd = read_accessor(src.doc, na, nuser);
    if (!nd) return Error{nd.error()};
    need_computed = false;
    for (size_t v = 0; v < nv; ++v) {
      const Eigen::Vector3d n =
          place.normal_matrix * Eigen::Vector3d(nd->at(v, 0), nd->at(v, 1), nd->at(v, 2));
      if (n.norm() > 1e-12)
        out.normals[v] = n.normalized().cast<float>();
      else
        need_computed = true;  // degenerate normals are replaced by computed ones
    }
  }
  if (need_computed) fill_computed_normals(rig, out);
  return {};
}

namespace {

// The primitive's part: named "<mesh> / <material>", its look from the material (io/gltf_material.h).
MeshPart primitive_part(const PrimitiveSource& src, const GltfMaterial& material) {
  MeshPart part = material.look;
  part.name = name_or(src.mesh().name, "mesh" + std::to_string(src.node().mesh));
  if (!material.look.name.empty()) part.name += " / " + material.look.name;
  return part;
}

void append_primitive(const PrimitiveSource& src, PrimitiveVertices&& pv, const GltfMaterial& material,
                      PrimitiveLook&& look, MeshBuilder& mb) {
  const size_t base = mb.positions.size();
  MeshPart part = primitive_part(src, material);
  look.texcoords.resize(pv.positions.size(), Eigen::Vector2f::Zero());
  look.colors.resize(pv.positions.size(), Eigen::Vector4f::Ones());
  mb.texcoords.insert(mb.texcoords.end(), look.texcoords.begin(), look.texcoords.end());
  mb.colors.insert(mb.colors.end(), look.colors.begin(), look.colors.end());
  part.first_index = static_cast<uint32_t>(mb.indices.size());
  part.index_count = static_cast<uint32_t>(pv.triangles.size());
  mb.positions.insert(mb.positions.end(), pv.positions.begin(), pv.positions.end());
  mb.normals.insert(mb.normals.end(), pv.normals.begin(), pv.normals.end());
  mb.joints.insert(mb.joints.end(), pv.joints.begin(), pv.joints.end());
  mb.weights.insert(mb.weights.end(), pv.weights.begin(), pv.weights.end());
  for (uint32_t i : pv.triangles) mb.indices.push_back(static_cast<uint32_t>(base + i));
  mb.parts.push_back(std::move(part));
  for (size_t k = 0; k < pv.morph_positions.size(); ++k) {
    auto& p = mb.morph_positions[k];
    p.insert(p.end(), pv.morph_positions[k].begin(), pv.morph_positions[k].end());
    auto& n = mb.morph_normals[k];
    if (pv.morph_normals[k].empty()) {
      n.resize(p.size(), Eigen::Vector3f::Zero());
    } else {
      n.insert(n.end(), pv.morph_normals[k].begin(), pv.morph_normals[k].end());
      mb.morph_has_normals[k] = 1;
    }
  }
}

// Starts the morph targets of a mesh node.
void begin_mesh_node(MeshBuilder& mb) {
  mb.morph_targets = -1;
  mb.morph_first_primitive.clear();
  mb.morph_positions.clear();
  mb.morph_normals.clear();
  mb.morph_has_normals.clear();
}

// Ends a mesh node whose vertices start at `first_vertex`: a MorphGroup when its primitives have targets.
void end_mesh_node(const GltfDocument& doc, int node, size_t first_vertex, MeshBuilder& mb, Rig& rig) {
  if (mb.morph_targets <= 0) return;
  MorphGroup g = morph_group_header(doc, node, mb.morph_targets, rig.report.warnings);
  g.first_vertex = static_cast<int>(first_vertex);
  g.vertex_count = static_cast<int>(mb.positions.size() - first_vertex);
  for (int k = 0; k < mb.morph_targets; ++k) {
    MorphTarget& t = g.targets[k];
    const auto& p = mb.morph_positions[k];
    t.position_deltas.resize(g.vertex_count, 3);
    for (int v = 0; v < g.vertex_count; ++v) t.position_deltas.row(v) = p[v].transpose();
    if (mb.morph_has_normals[k]) {
      t.normal_deltas.resize(g.vertex_count, 3);
      for (int v = 0; v < g.vertex_count; ++v) t.normal_deltas.row(v) = mb.morph_normals[k][v].transpose();
    }
  }
  rig.report.notes.push_back(std::to_string(mb.morph_targets) + " blend shape" + (mb.morph_targets == 1 ? "" : "s") +
                             " on mesh " + g.name);
  mb.morphs.push_back(std::move(g));
}

// One primitive, stage after stage. Skin weights are read even when the mesh is not wanted: they decide
// which joints deform.
Status read_primitive(PrimitiveSource& src, const ImportOptions& options, Rig& rig, MeshBuilder& mb,
                      MeshCounters& counters) {
  const tinygltf::Primitive& prim = src.primitive();
  src.mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (!is_triangle_mode(src.mode)) {
    ++counters.skipped_primitives;
    return {};
  }
  if (Status st = check_positions(src); !st) return st;
  // glTF: every primitive of a mesh has the same number of targets.
  if (mb.morph_targets < 0) {
    mb.morph_targets = static_cast<int>(prim.targets.size());
    mb.morph_first_primitive = src.path;
    mb.morph_positions.assign(prim.targets.size(), {});
    mb.morph_normals.assign(prim.targets.size(), {});
    mb.morph_has_normals.assign(prim.targets.size(), 0);
  } else if (static_cast<int>(prim.targets.size()) != mb.morph_targets) {
    return src.error(src.path + ": has " + std::to_string(prim.targets.size()) + " morph targets but " +
                     mb.morph_first_primitive + " of the same mesh has " + std::to_string(mb.morph_targets));
  }

  PrimitiveVertices pv;
  if (src.skinned()) {
    if (Status st = read_skin_weights(src, rig, counters, pv); !st) return st;
  } else {
    rigid_weights(src, rig, pv);
  }
  if (!options.load_mesh) return {};

  const PrimitivePlacement place = primitive_placement(src);
  if (Status st = read_triangles(src, place, pv); !st) return st;
  if (mb.positions.size() + src.vertex_count > size_t(0xffffffffu)) return src.error("too many vertices");
  if (Status st = read_positions(src, place, pv); !st) return st;
  if (Status st = read_normals(src, place, rig, pv); !st) return st;
  if (Status st = read_morph_targets(src, place, pv); !st) return st;
  GltfMaterial material = prim.material >= 0 && prim.material < static_cast<int>(mb.materials.size())
                              ? mb.materials[prim.material]
                              : default_gltf_material();
  PrimitiveLook look;
  if (Status st = read_primitive_look(src, material, rig.report.warnings, look); !st) return st;
  mb.any_texcoords |= !look.texcoords.empty();
  mb.any_colors |= !look.colors.empty();
  append_primitive(src, std::move(pv), material, std::move(look), mb);
  return {};
}

void add_mesh_notes(int detached, const MeshCounters& counters, ImportReport& report) {
  if (detached)
    report.notes.push_back(std::to_string(detached) +
                           " mesh node(s) are attached to no joint and are left out");
  if (counters.skipped_primitives)
    report.notes.push_back(std::to_string(counters.skipped_primitives) +
                           " point/line primitive(s) are left out");
  if (counters.partial_nan_weights)
    report.notes.push_back(std::to_string(counters.partial_nan_weights) +
                           " vertices have some NaN weights; renormalised over their finite weights");
  if (const int n = counters.weights_by_edges + counters.weights_by_distance + counters.weights_to_node_joint)
    report.notes.push_back(
        std::to_string(n) + " vertices have no usable weight (all NaN or zero); repaired: " +
        std::to_string(counters.weights_by_edges) + " from their nearest weighted neighbour by mesh edges, " +
        std::to_string(counters.weights_by_distance) + " from the nearest weighted vertex by distance, " +
        std::to_string(counters.weights_to_node_joint) + " bound rigidly to the mesh node's joint");
  if (counters.extra_influences)
    report.notes.push_back(std::to_string(counters.extra_influences) + " vertices have more than " +
                           std::to_string(kMaxInfluences) + " influences; the largest are kept");
}

void store_mesh(MeshBuilder&& mb, SkinnedMesh& out) {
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
  out.texcoords.resize(mb.any_texcoords ? nv : 0, 2);
  for (Eigen::Index v = 0; v < out.texcoords.rows(); ++v) out.texcoords.row(v) = mb.texcoords[v].transpose();
  out.colors.resize(mb.any_colors ? nv : 0, 4);
  for (Eigen::Index v = 0; v < out.colors.rows(); ++v) out.colors.row(v) = mb.colors[v].transpose();
  out.indices = std::move(mb.indices);
  out.parts = std::move(mb.parts);
  out.morphs = std::move(mb.morphs);
}

}  // namespace

Status import_gltf_meshes(const GltfDocument& doc, const GltfRigFrames& frames, const ImportOptions& options,
                          Rig& rig) {
  const auto& m = doc.model;
  MeshBuilder mb;
  if (options.load_mesh) mb.materials = import_gltf_materials(doc, rig.mesh.images, rig.report.warnings);
  MeshCounters counters;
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
    const size_t first_vertex = mb.positions.size();
    begin_mesh_node(mb);
    for (int p = 0; p < static_cast<int>(m.meshes[node.mesh].primitives.size()); ++p) {
      PrimitiveSource src{doc,
                          frames,
                          n,
                          p,
                          rigid_joint,
                          TINYGLTF_MODE_TRIANGLES,
                          "meshes/" + std::to_string(node.mesh) + "/primitives/" + std::to_string(p),
                          0};
      if (Status st = read_primitive(src, options, rig, mb, counters); !st) return st;
    }
    end_mesh_node(doc, n, first_vertex, mb, rig);
  }
  add_mesh_notes(detached, counters, rig.report);
  store_mesh(std::move(mb), rig.mesh);
  return {};
}

}  // namespace tangible::io
