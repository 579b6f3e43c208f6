#include "io/gltf_repair.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <tuple>

#include "io/gltf_accessor.h"
#include "io/gltf_skin_weights.h"

namespace tangible::io {
namespace {

using nlohmann::json;

// The validator's check of one vertex (glTF-Validator 2.0): the float32 sum of the non-zero weights, in
// its order (component by component, each set in turn), within 2e-7 per non-zero weight of 1, and no
// negative weight.
bool weights_pass_validator(const std::vector<float>& w, size_t sets) {
  float sum = 0;
  double tolerance = 0;
  for (size_t c = 0; c < 4; ++c)
    for (size_t s = 0; s < sets; ++s) {
      const float x = w[s * 4 + c];
      if (x < 0) return false;
      if (x == 0) continue;
      sum += x;
      tolerance += 2e-7;
    }
  return std::abs(double(sum) - 1.0) <= tolerance;
}

// Scales the weights to sum 1, then moves float round-off onto the largest weight until the validator's
// float32 sum agrees. All weights non-negative and some positive.
void normalise_weights(std::vector<float>& w, size_t sets) {
  double total = 0;
  for (float x : w) total += x;
  size_t largest = 0;
  for (size_t k = 0; k < w.size(); ++k) {
    w[k] = static_cast<float>(w[k] / total);
    if (w[k] > w[largest]) largest = k;
  }
  for (int round = 0; round < 4 && !weights_pass_validator(w, sets); ++round) {
    float sum = 0;
    for (size_t c = 0; c < 4; ++c)
      for (size_t s = 0; s < sets; ++s) sum += w[s * 4 + c];
    w[largest] += 1.0f - sum;
  }
}

struct WeightSets {
  std::vector<int> joints, weights;  // accessor indices of JOINTS_n and WEIGHTS_n, n = 0..
  bool operator<(const WeightSets& o) const {
    return std::tie(joints, weights) < std::tie(o.joints, o.weights);
  }
};

// New accessors for the primitives that use `sets`, or none when every vertex passes. `count` counts the
// vertices repaired.
Result<WeightSets> repaired_weight_sets(const GltfDocument& source, const WeightSets& sets,
                                        const std::string& user, const SkinWeightRows* imported,
                                        GltfBuilder& out, int* count) {
  const size_t n = sets.weights.size();
  std::vector<AccessorData> joints(n), weights(n);
  for (size_t s = 0; s < n; ++s) {
    auto j = read_accessor(source, sets.joints[s], user + "/attributes/JOINTS_" + std::to_string(s));
    if (!j) return Error{j.error()};
    // NaN weights are repaired (below), as the importer repairs them; infinity stays an error.
    auto w = read_accessor(source, sets.weights[s], user + "/attributes/WEIGHTS_" + std::to_string(s),
                           NonFinite::kKeepNaN);
    if (!w) return Error{w.error()};
    if (j->components != 4 || w->components != 4 || j->count != w->count ||
        (s > 0 && w->count != weights[0].count))
      return Error{source.filename + ": " + user +
                   ": JOINTS_n and WEIGHTS_n are not VEC4 accessors of one count"};
    joints[s] = std::move(*j);
    weights[s] = std::move(*w);
  }
  const size_t nv = weights[0].count;
  std::vector<float> fixed_weights(nv * 4 * n);
  std::vector<uint16_t> fixed_joints(nv * 4 * n);
  *count = 0;
  bool joints_changed = false;
  for (size_t v = 0; v < nv; ++v) {
    std::vector<float> w(4 * n);
    for (size_t s = 0; s < n; ++s)
      for (int c = 0; c < 4; ++c) {
        w[s * 4 + c] = static_cast<float>(weights[s].at(v, c));
        fixed_joints[(s * nv + v) * 4 + c] = static_cast<uint16_t>(joints[s].at(v, c));
      }
    if (!weights_pass_validator(w, n)) {
      ++*count;
      for (float& x : w) x = x > 0 ? x : 0.0f;
      if (std::all_of(w.begin(), w.end(), [](float x) { return x == 0; })) {
        // No usable weight (all NaN or zero): the row the importer gave it (a neighbour's, or rigid on
        // the joint at or above the mesh node), else weight 1 on the skin's first joint.
        std::fill(w.begin(), w.end(), 0.0f);
        for (size_t s = 0; s < n; ++s)
          for (int c = 0; c < 4; ++c) fixed_joints[(s * nv + v) * 4 + c] = 0;
        if (imported && v < imported->weights.size()) {
          for (size_t k = 0; k < size_t(kMaxInfluences) && k < 4 * n; ++k) {
            if (!(imported->weights[v][k] > 0)) continue;
            w[k] = imported->weights[v][k];  // entry k: set k / 4, component k % 4
            fixed_joints[((k / 4) * nv + v) * 4 + k % 4] = imported->joints[v][k];
          }
        }
        if (std::all_of(w.begin(), w.end(), [](float x) { return x == 0; })) w[0] = 1.0f;
        normalise_weights(w, n);
        joints_changed = true;
      } else {
        normalise_weights(w, n);
      }
    }
    for (size_t s = 0; s < n; ++s)
      for (int c = 0; c < 4; ++c) fixed_weights[(s * nv + v) * 4 + c] = w[s * 4 + c];
  }
  if (*count == 0) return sets;
  WeightSets fixed = sets;
  for (size_t s = 0; s < n; ++s) {
    const auto first = fixed_weights.begin() + s * nv * 4;
    fixed.weights[s] =
        out.add_float_accessor(std::vector<float>(first, first + nv * 4), 4, kGltfArrayBuffer, false);
    if (!joints_changed) continue;
    const auto jfirst = fixed_joints.begin() + s * nv * 4;
    const std::vector<uint16_t> j(jfirst, jfirst + nv * 4);
    if (source.model.accessors[sets.joints[s]].componentType == kGltfUnsignedByte)
      fixed.joints[s] = out.add_integer_accessor(std::vector<uint8_t>(j.begin(), j.end()), 4,
                                                 kGltfUnsignedByte, kGltfArrayBuffer);
    else
      fixed.joints[s] = out.add_integer_accessor(j, 4, kGltfUnsignedShort, kGltfArrayBuffer);
  }
  return fixed;
}

// Whether a mesh (attributes, indices, morph targets), skin or animation sampler refers to accessor `a`.
bool accessor_in_use(const json& doc, int a) {
  auto refers = [a](const json& object, const char* key) {
    return object.contains(key) && object[key].is_number_integer() && object[key].get<int>() == a;
  };
  auto any_value = [a](const json& map) {
    for (const auto& [name, index] : map.items())
      if (index.is_number_integer() && index.get<int>() == a) return true;
    return false;
  };
  if (doc.contains("meshes"))
    for (const json& mesh : doc["meshes"])
      for (const json& prim : mesh["primitives"]) {
        if (refers(prim, "indices") || (prim.contains("attributes") && any_value(prim["attributes"])))
          return true;
        if (prim.contains("targets"))
          for (const json& target : prim["targets"])
            if (any_value(target)) return true;
      }
  if (doc.contains("skins"))
    for (const json& skin : doc["skins"])
      if (refers(skin, "inverseBindMatrices")) return true;
  if (doc.contains("animations"))
    for (const json& animation : doc["animations"])
      if (animation.contains("samplers"))
        for (const json& sampler : animation["samplers"])
          if (refers(sampler, "input") || refers(sampler, "output")) return true;
  return false;
}

Status repair_weights(const GltfDocument& source, GltfBuilder& out, std::vector<std::string>& repairs) {
  json& doc = out.doc;
  if (!doc.contains("meshes")) return {};
  std::map<WeightSets, WeightSets> done;  // accessors shared by primitives are repaired once
  for (size_t m = 0; m < doc["meshes"].size(); ++m) {
    json& primitives = doc["meshes"][m]["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      json& attributes = primitives[p]["attributes"];
      WeightSets sets;
      for (int s = 0; attributes.contains("WEIGHTS_" + std::to_string(s)) &&
                      attributes.contains("JOINTS_" + std::to_string(s));
           ++s) {
        sets.weights.push_back(attributes["WEIGHTS_" + std::to_string(s)].get<int>());
        sets.joints.push_back(attributes["JOINTS_" + std::to_string(s)].get<int>());
      }
      if (sets.weights.empty()) continue;
      const std::string user = "meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
      auto found = done.find(sets);
      if (found == done.end()) {
        // The importer's rows for the primitive (through the first node that skins this mesh), whose
        // repairs of rows without usable weight the export writes.
        std::optional<SkinWeightRows> imported;
        for (size_t n = 0; n < source.model.nodes.size() && !imported; ++n) {
          const tinygltf::Node& node = source.model.nodes[n];
          if (node.mesh != int(m) || node.skin < 0) continue;
          auto rows = read_skin_weight_rows(source, int(n), int(p));
          if (!rows) return Error{rows.error()};
          imported = std::move(*rows);
        }
        int count = 0;
        auto fixed = repaired_weight_sets(source, sets, user, imported ? &*imported : nullptr, out, &count);
        if (!fixed) return Error{fixed.error()};
        found = done.emplace(sets, *fixed).first;
        if (count > 0)
          repairs.push_back(user + ": skin weights of " + std::to_string(count) + " vertices renormalised");
      }
      for (size_t s = 0; s < sets.weights.size(); ++s) {
        attributes["WEIGHTS_" + std::to_string(s)] = found->second.weights[s];
        attributes["JOINTS_" + std::to_string(s)] = found->second.joints[s];
      }
    }
  }
  // A replaced weights accessor that nothing uses any more still holds the source's values, which the
  // validator checks even unused (NaN: ACCESSOR_INVALID_FLOAT): it becomes a copy of its replacement.
  std::map<int, int> replaced;  // old weights accessor -> its replacement
  for (const auto& [before, after] : done)
    for (size_t s = 0; s < before.weights.size(); ++s)
      if (before.weights[s] != after.weights[s]) replaced.emplace(before.weights[s], after.weights[s]);
  for (const auto& [old_accessor, replacement] : replaced)
    if (!accessor_in_use(doc, old_accessor)) doc["accessors"][old_accessor] = doc["accessors"][replacement];
  return {};
}

bool is_ancestor_or_self(const std::vector<int>& parent, int ancestor, int node) {
  for (int n = node; n >= 0; n = parent[n])
    if (n == ancestor) return true;
  return false;
}

void repair_skin_skeletons(const GltfDocument& source, GltfBuilder& out, std::vector<std::string>& repairs) {
  json& doc = out.doc;
  if (!doc.contains("skins")) return;
  const std::vector<int>& parent = source.parent;
  for (size_t s = 0; s < doc["skins"].size(); ++s) {
    json& skin = doc["skins"][s];
    if (!skin.contains("skeleton") || !skin.contains("joints") || skin["joints"].empty()) continue;
    const std::vector<int> joints = skin["joints"].get<std::vector<int>>();
    auto common_root = [&](int node) {
      return std::all_of(joints.begin(), joints.end(),
                         [&](int j) { return is_ancestor_or_self(parent, node, j); });
    };
    const int given = skin["skeleton"].get<int>();
    if (common_root(given)) continue;
    int lowest = -1;
    for (int n = joints[0]; n >= 0 && lowest < 0; n = parent[n])
      if (common_root(n)) lowest = n;
    const std::string what = "skins/" + std::to_string(s) + ": skeleton nodes/" + std::to_string(given) +
                             " is not a common root of the skin's joints; ";
    if (lowest >= 0) {
      skin["skeleton"] = lowest;
      repairs.push_back(what + "set to nodes/" + std::to_string(lowest) + ", their lowest common root");
    } else {
      skin.erase("skeleton");
      repairs.push_back(what + "removed (the joints have no common root)");
    }
  }
}

void repair_node_rotations(GltfBuilder& out, std::vector<std::string>& repairs) {
  json& doc = out.doc;
  if (!doc.contains("nodes")) return;
  int count = 0;
  for (json& node : doc["nodes"]) {
    if (!node.contains("rotation")) continue;
    std::vector<double> q = node["rotation"].get<std::vector<double>>();
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) <= 5e-6 || !(norm > 0)) continue;
    for (double& c : q) c /= norm;
    node["rotation"] = q;
    ++count;
  }
  if (count > 0)
    repairs.push_back(std::to_string(count) + " node rotation(s) normalised to unit quaternions");
}

}  // namespace

Result<std::vector<std::string>> repair_gltf_for_export(const GltfDocument& source, GltfBuilder& out) {
  std::vector<std::string> repairs;
  if (Status s = repair_weights(source, out, repairs); !s) return Error{s.error()};
  repair_skin_skeletons(source, out, repairs);
  repair_node_rotations(out, repairs);
  return repairs;
}

}  // namespace tangible::io
