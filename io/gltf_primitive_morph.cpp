#include "io/gltf_primitive_morph.h"

#include <cmath>
#include <set>

#include <Eigen/LU>

#include "io/gltf_primitive.h"

namespace tangible::io {
namespace {

// One target attribute of a primitive, read and checked: VEC3 with one element per vertex.
Result<AccessorData> read_target_attribute(const PrimitiveSource& src, int accessor, const std::string& user) {
  if (Status st = check_accessor_format(src.doc, accessor, user, {TINYGLTF_TYPE_VEC3},
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                                         TINYGLTF_COMPONENT_TYPE_SHORT});
      !st)
    return Error{st.error()};
  if (Status st = src.check_vertex_count(accessor, user); !st) return Error{st.error()};
  return read_accessor(src.doc, accessor, user);
}

}  // namespace

Status read_morph_targets(const PrimitiveSource& src, const PrimitivePlacement& place, PrimitiveVertices& out) {
  const auto& targets = src.primitive().targets;
  const size_t nv = src.vertex_count;
  out.morph_positions.assign(targets.size(), std::vector<Eigen::Vector3f>(nv, Eigen::Vector3f::Zero()));
  out.morph_normals.assign(targets.size(), {});
  // The placed normal is N n / |N n|: a normal delta d becomes N d / |N n| so that the morphed normal keeps
  // its direction N (n + w d) after renormalising. Vertices without a usable file normal (computed ones) use
  // the scale of N's average stretch.
  std::vector<double> normal_scale;
  auto normal_scales = [&]() -> Status {
    if (!normal_scale.empty()) return {};
    const double det = std::abs(place.normal_matrix.determinant());
    normal_scale.assign(nv, det > 0 && std::isfinite(det) ? 1.0 / std::cbrt(det) : 1.0);
    const int na = src.attribute("NORMAL");
    if (na < 0) return {};
    auto nd = read_accessor(src.doc, na, src.attribute_path("NORMAL"));  // format checked by read_normals
    if (!nd) return Error{nd.error()};
    for (size_t v = 0; v < nv && v < nd->count; ++v) {
      const double len = (place.normal_matrix * Eigen::Vector3d(nd->at(v, 0), nd->at(v, 1), nd->at(v, 2))).norm();
      if (len > 1e-12) normal_scale[v] = 1.0 / len;
    }
    return {};
  };
  for (size_t k = 0; k < targets.size(); ++k) {
    const std::string tw = src.path + "/targets/" + std::to_string(k);
    if (auto it = targets[k].find("POSITION"); it != targets[k].end()) {
      auto d = read_target_attribute(src, it->second, tw + "/POSITION");
      if (!d) return Error{d.error()};
      for (size_t v = 0; v < nv; ++v)
        out.morph_positions[k][v] = (place.linear * Eigen::Vector3d(d->at(v, 0), d->at(v, 1), d->at(v, 2))).cast<float>();
    }
    if (auto it = targets[k].find("NORMAL"); it != targets[k].end()) {
      auto d = read_target_attribute(src, it->second, tw + "/NORMAL");
      if (!d) return Error{d.error()};
      if (Status st = normal_scales(); !st) return st;
      out.morph_normals[k].resize(nv);
      for (size_t v = 0; v < nv; ++v)
        out.morph_normals[k][v] =
            (normal_scale[v] * (place.normal_matrix * Eigen::Vector3d(d->at(v, 0), d->at(v, 1), d->at(v, 2)))).cast<float>();
    }
  }
  return {};
}

MorphGroup morph_group_header(const GltfDocument& doc, int node_index, int target_count,
                              std::vector<std::string>& warnings) {
  const tinygltf::Node& node = doc.model.nodes[node_index];
  const tinygltf::Mesh& mesh = doc.model.meshes[node.mesh];
  const std::string mw = "meshes/" + std::to_string(node.mesh);
  MorphGroup g;
  g.name = !node.name.empty() ? node.name : !mesh.name.empty() ? mesh.name : "mesh" + std::to_string(node.mesh);
  g.gltf_node = node_index;
  g.targets.resize(target_count);
  for (int k = 0; k < target_count; ++k) g.targets[k].name = g.name + " " + std::to_string(k);

  // Names: the common convention mesh.extras.targetNames, an array of #T strings.
  const nlohmann::json* names = nullptr;
  if (doc.json.contains("meshes") && doc.json["meshes"].is_array() && node.mesh < int(doc.json["meshes"].size())) {
    const nlohmann::json& jm = doc.json["meshes"][node.mesh];
    if (jm.is_object() && jm.contains("extras") && jm["extras"].is_object() && jm["extras"].contains("targetNames"))
      names = &jm["extras"]["targetNames"];
  }
  const std::string fallback = "; the targets are named \"" + g.name + " 0\" ...";
  if (names) {
    const std::string nw = doc.filename + ": " + mw + "/extras/targetNames";
    if (!names->is_array() || int(names->size()) != target_count) {
      warnings.push_back(nw + ": " +
                         (names->is_array() ? std::to_string(names->size()) + " names for "
                                            : std::string("not an array of names for ")) +
                         std::to_string(target_count) + " targets" + fallback);
    } else {
      std::set<std::string> seen;
      for (int k = 0; k < target_count; ++k) {
        const nlohmann::json& n = (*names)[k];
        if (!n.is_string() || n.get<std::string>().empty()) {
          warnings.push_back(nw + "/" + std::to_string(k) + ": not a non-empty string; the target is named \"" +
                             g.targets[k].name + "\"");
        } else if (!seen.insert(n.get<std::string>()).second) {
          warnings.push_back(nw + "/" + std::to_string(k) + ": \"" + n.get<std::string>() +
                             "\" names an earlier target too; this one is named \"" + g.targets[k].name + "\"");
        } else {
          g.targets[k].name = n.get<std::string>();
        }
      }
    }
  }

  // Default weights: the node's, else the mesh's, else 0.
  auto weights_of = [&](const std::vector<double>& w, const std::string& where) {
    if (w.empty()) return false;
    if (int(w.size()) != target_count) {
      warnings.push_back(doc.filename + ": " + where + "/weights: " + std::to_string(w.size()) + " weights for " +
                         std::to_string(target_count) + " targets; not used");
      return false;
    }
    g.default_weights.assign(w.begin(), w.end());
    return true;
  };
  if (!weights_of(node.weights, "nodes/" + std::to_string(node_index)) && !weights_of(mesh.weights, mw))
    g.default_weights.assign(target_count, 0.0f);
  return g;
}

}  // namespace tangible::io
