#include "io/vrm_expressions.h"

#include <algorithm>
#include <set>

#include "io/vrm_humanoid.h"

namespace tangible::io {

namespace {

using nlohmann::json;

// The morph channel of target `index` of the group on glTF node `node` (or of mesh `mesh` when node < 0);
// -1 when no group; -2 when the group has no such target.
int expression_channel(const json& gltf, const std::vector<MorphGroup>& groups, long long node,
                       long long mesh, long long index) {
  const json& nodes = gltf.contains("nodes") && gltf["nodes"].is_array() ? gltf["nodes"] : json::array();
  int first = 0;
  for (const MorphGroup& g : groups) {
    bool match = false;
    if (node >= 0)
      match = g.gltf_node == node;
    else if (g.gltf_node >= 0 && static_cast<size_t>(g.gltf_node) < nodes.size() &&
             nodes[g.gltf_node].is_object() && nodes[g.gltf_node].contains("mesh") &&
             nodes[g.gltf_node]["mesh"].is_number_integer())
      match = nodes[g.gltf_node]["mesh"].get<long long>() == mesh;
    if (match)
      return index >= 0 && index < static_cast<long long>(g.targets.size()) ? first + static_cast<int>(index)
                                                                            : -2;
    first += static_cast<int>(g.targets.size());
  }
  return -1;
}

}  // namespace

Result<std::vector<VrmExpression>> read_vrm_expressions(const json& gltf,
                                                        const std::vector<MorphGroup>& groups,
                                                        const std::string& filename) {
  std::vector<VrmExpression> out;
  const int version = vrm_version(gltf);
  if (version < 0) return out;
  auto bind = [&](VrmExpression& e, const json& b, bool vrm0, const std::string& at) -> Status {
    const char* target_key = vrm0 ? "mesh" : "node";
    if (!b.is_object() || !b.contains(target_key) || !b[target_key].is_number_integer() ||
        !b.contains("index") || !b["index"].is_number_integer())
      return Error{at + ": needs integer " + target_key + " and index"};
    const double scale = vrm0 ? 0.01 : 1.0;  // 0.x weights are percent
    const double w =
        b.contains("weight") && b["weight"].is_number() ? b["weight"].get<double>() * scale : 1.0;
    const long long target = b[target_key].get<long long>(), index = b["index"].get<long long>();
    const int channel = expression_channel(gltf, groups, vrm0 ? -1 : target, vrm0 ? target : -1, index);
    if (channel == -2)
      return Error{at + ": target " + std::to_string(index) + " of " + target_key + " " +
                   std::to_string(target) + " is not a blend shape of it"};
    if (channel >= 0) e.channels.emplace_back(channel, static_cast<float>(std::clamp(w, 0.0, 1.0)));
    return {};
  };
  if (version == 1) {
    const json& ext = gltf["extensions"]["VRMC_vrm"];
    if (!ext.is_object() || !ext.contains("expressions")) return out;
    const std::string where = filename + ": extensions.VRMC_vrm.expressions";
    const json& ex = ext["expressions"];
    if (!ex.is_object()) return Error{where + ": is not an object"};
    for (const char* kind : {"preset", "custom"}) {
      if (!ex.contains(kind)) continue;
      if (!ex[kind].is_object()) return Error{where + "." + kind + ": is not an object"};
      for (auto it = ex[kind].begin(); it != ex[kind].end(); ++it) {
        VrmExpression e;
        e.name = it.key();
        e.preset = std::string(kind) == "preset";
        const std::string at = where + "." + kind + "." + it.key();
        if (!it.value().is_object()) return Error{at + ": is not an object"};
        if (it.value().contains("morphTargetBinds")) {
          const json& binds = it.value()["morphTargetBinds"];
          if (!binds.is_array()) return Error{at + ".morphTargetBinds: is not a list"};
          for (size_t i = 0; i < binds.size(); ++i)
            if (Status st = bind(e, binds[i], false, at + ".morphTargetBinds[" + std::to_string(i) + "]");
                !st)
              return Error{st.error()};
        }
        out.push_back(std::move(e));
      }
    }
    return out;
  }
  const json& ext = gltf["extensions"]["VRM"];
  if (!ext.is_object() || !ext.contains("blendShapeMaster")) return out;
  const std::string where = filename + ": extensions.VRM.blendShapeMaster";
  const json& master = ext["blendShapeMaster"];
  if (!master.is_object() || (master.contains("blendShapeGroups") && !master["blendShapeGroups"].is_array()))
    return Error{where + ".blendShapeGroups: is not a list"};
  if (!master.contains("blendShapeGroups")) return out;
  const json& list = master["blendShapeGroups"];
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + ".blendShapeGroups[" + std::to_string(i) + "]";
    const json& g = list[i];
    if (!g.is_object()) return Error{at + ": is not an object"};
    VrmExpression e;
    const std::string preset =
        g.contains("presetName") && g["presetName"].is_string() ? g["presetName"].get<std::string>() : "";
    e.preset = !preset.empty() && preset != "unknown";
    e.name = e.preset ? preset
                      : (g.contains("name") && g["name"].is_string() ? g["name"].get<std::string>()
                                                                     : "expression" + std::to_string(i));
    if (g.contains("binds")) {
      if (!g["binds"].is_array()) return Error{at + ".binds: is not a list"};
      for (size_t k = 0; k < g["binds"].size(); ++k)
        if (Status st = bind(e, g["binds"][k], true, at + ".binds[" + std::to_string(k) + "]"); !st)
          return Error{st.error()};
    }
    out.push_back(std::move(e));
  }
  return out;
}

int name_vrm_expression_targets(const std::vector<VrmExpression>& expressions,
                                std::vector<MorphGroup>& groups) {
  int renamed = 0;
  std::set<int> named;  // a blend shape two expressions use keeps the first one's name
  for (const VrmExpression& e : expressions) {
    if (e.channels.size() != 1 || e.channels[0].second < 0.999f || !named.insert(e.channels[0].first).second)
      continue;
    int channel = e.channels[0].first;
    for (MorphGroup& g : groups) {
      if (channel < static_cast<int>(g.targets.size())) {
        MorphTarget& t = g.targets[channel];
        t.name = e.name + " (" + t.name + ")";
        ++renamed;
        break;
      }
      channel -= static_cast<int>(g.targets.size());
    }
  }
  return renamed;
}

}  // namespace tangible::io
