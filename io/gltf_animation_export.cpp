#include "io/gltf_animation_export.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>

#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"
#include "io/gltf_builder.h"
#include "io/gltf_document.h"
#include "io/gltf_export.h"
#include "io/gltf_repair.h"
#include "io/gltf_write.h"
#include "io/keyframe_reduction.h"

namespace tangible::io {

namespace {

using nlohmann::json;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// #nodes parent node of every node of the JSON, -1 for none.
std::vector<int> json_node_parents(const json& doc) {
  const size_t n = doc.contains("nodes") ? doc["nodes"].size() : 0;
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (doc["nodes"][i].contains("children"))
      for (const json& c : doc["nodes"][i]["children"])
        if (c.get<size_t>() < n) parent[c.get<size_t>()] = static_cast<int>(i);
  return parent;
}

Eigen::Matrix4d json_node_matrix(const json& node) {
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i % 4, i / 4) = node["matrix"][i].get<double>();
  return m;
}

// Node rotation from skeleton-local rotation: undo the non-joint nodes folded between the parent joint and
// this joint (identity when there are none). `joint_node`: #J node of each joint.
std::vector<Eigen::Quaterniond> fold_rotations(const json& doc, const std::vector<int>& parent,
                                               const Skeleton& skel, const std::vector<int>& joint_node) {
  auto node_rotation = [&](int n) {
    const json& node = doc["nodes"][n];
    if (node.contains("matrix")) return decompose(json_node_matrix(node)).rotation;
    if (node.contains("rotation")) {
      const std::vector<double> r = node["rotation"].get<std::vector<double>>();
      return Eigen::Quaterniond(r[3], r[0], r[1], r[2]).normalized();
    }
    return Eigen::Quaterniond::Identity();
  };
  std::vector<Eigen::Quaterniond> fold(skel.joint_count(), Eigen::Quaterniond::Identity());
  for (int j = 0; j < skel.joint_count(); ++j) {
    const int p = skel.parents[j];
    if (p < 0) continue;
    const int target = joint_node[p];
    std::vector<int> between;
    int n = parent[joint_node[j]];
    for (int guard = 0; n >= 0 && n != target && guard < static_cast<int>(parent.size()); ++guard) {
      between.push_back(n);
      n = parent[n];
    }
    if (n != target) continue;
    Eigen::Quaterniond f = Eigen::Quaterniond::Identity();
    for (auto it = between.rbegin(); it != between.rend(); ++it) f = f * node_rotation(*it);
    fold[j] = f;
  }
  return fold;
}

// Animated nodes must use TRS, not a matrix (glTF 2.0 §5.25).
void matrix_to_trs(json& node) {
  if (!node.contains("matrix")) return;
  const Trs t = decompose(json_node_matrix(node));
  node.erase("matrix");
  node["translation"] = {t.translation.x(), t.translation.y(), t.translation.z()};
  node["rotation"] = {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()};
  node["scale"] = {t.scale.x(), t.scale.y(), t.scale.z()};
}

// The content the takes are added to: the character's file (repaired, `repairs` says how) or, for a rig
// without a file, the rig as build_rig_gltf writes it. `joint_node`: #J node of each joint in it.
Result<GltfBuilder> take_export_content(const Rig& rig, const std::string& out_name,
                                        std::vector<int>& joint_node, std::vector<std::string>& repairs,
                                        std::string& decompressed) {
  const Skeleton& skel = rig.skeleton;
  if (rig.source_path.empty()) {
    auto built = build_rig_gltf(rig, out_name);
    if (!built) return Error{built.error()};
    joint_node.resize(skel.joint_count());
    for (int j = 0; j < skel.joint_count(); ++j) joint_node[j] = j;  // build_rig_gltf: node j is joint j
    return built;
  }
  auto source = load_gltf_document(rig.source_path);
  if (!source) return Error{source.error()};
  auto built = gltf_builder_from_document(*source);
  if (!built) return Error{built.error()};
  auto repaired = repair_gltf_for_export(*source, *built);
  if (!repaired) return Error{repaired.error()};
  repairs = std::move(*repaired);
  const GltfCompressionSummary& c = source->compression;
  if (c.any()) {
    decompressed = "written uncompressed: the source's";
    if (c.draco_primitives > 0)
      decompressed += " KHR_draco_mesh_compression (" + std::to_string(c.draco_primitives) + " primitive" +
                      (c.draco_primitives == 1 ? ")" : "s)");
    if (c.draco_primitives > 0 && c.meshopt_views > 0) decompressed += " and";
    if (c.meshopt_views > 0)
      decompressed += " EXT_meshopt_compression (" + std::to_string(c.meshopt_views) + " bufferView" +
                      (c.meshopt_views == 1 ? ")" : "s)");
    decompressed += " was decoded";
  }
  joint_node = skel.gltf_nodes;
  for (int j = 0; j < skel.joint_count(); ++j)
    if (j >= static_cast<int>(joint_node.size()) || joint_node[j] < 0 ||
        joint_node[j] >= static_cast<int>(source->model.nodes.size()))
      return Error{out_name + ": joint " + skel.names[j] + " names a node which " + source->filename +
                   " does not have"};
  return built;
}

// #groups: the output node of each morph group (SkinnedMesh::morphs), which a weights channel targets: the
// group's own node in the character's file; for a rig without a file, the nodes with a morphed mesh in the
// order build_rig_gltf writes them (one per group, in group order). Fails when they do not match the rig.
Status morph_group_nodes(const Rig& rig, const json& doc, const std::string& out_name, std::vector<int>& out) {
  out.clear();
  const auto& groups = rig.mesh.morphs;
  if (groups.empty()) return {};
  const json& nodes = doc.contains("nodes") ? doc["nodes"] : json::array();
  const json& meshes = doc.contains("meshes") ? doc["meshes"] : json::array();
  auto target_count = [&](int node) -> int {
    if (node < 0 || node >= static_cast<int>(nodes.size()) || !nodes[node].contains("mesh")) return 0;
    const size_t m = nodes[node]["mesh"].get<size_t>();
    if (m >= meshes.size() || !meshes[m].contains("primitives") || meshes[m]["primitives"].empty()) return 0;
    const json& prim = meshes[m]["primitives"][0];
    return prim.contains("targets") ? static_cast<int>(prim["targets"].size()) : 0;
  };
  if (rig.source_path.empty()) {
    for (int n = 0; n < static_cast<int>(nodes.size()); ++n)
      if (target_count(n) > 0) out.push_back(n);
  } else {
    for (const MorphGroup& g : groups) out.push_back(g.gltf_node);
  }
  if (out.size() != groups.size())
    return Error{out_name + ": the written content has " + std::to_string(out.size()) +
                 " morphed mesh nodes, the character has " + std::to_string(groups.size()) + " morph groups"};
  for (size_t g = 0; g < groups.size(); ++g)
    if (target_count(out[g]) != static_cast<int>(groups[g].targets.size()))
      return Error{out_name + ": morph group " + groups[g].name + ": node " + std::to_string(out[g]) +
                   " does not instance a mesh with " + std::to_string(groups[g].targets.size()) + " targets"};
  return {};
}

}  // namespace

Result<AnimationExportReport> export_gltf_with_takes(const Rig& rig, const std::vector<Take>& takes,
                                                     const std::string& out_path,
                                                     const AnimationExportOptions& options) {
  const std::string out_name = std::filesystem::path(out_path).filename().string();
  const std::string ext = lower_extension(out_path);
  if (ext != ".glb" && ext != ".gltf" && ext != ".vrm")
    return Error{out_name + ": the output must end in .glb, .gltf or .vrm"};
  const Skeleton& skel = rig.skeleton;
  const int joints = skel.joint_count();
  const std::vector<int> roots = skel.roots();
  for (const Take& t : takes) {
    for (size_t k = 0; k < t.keys.size(); ++k) {
      const TakeKey& key = t.keys[k];
      const std::string where = out_name + ": take '" + t.name + "' key " + std::to_string(k) + ": ";
      if (!key.partial &&
          (static_cast<int>(key.rotations.size()) != joints || key.root_translations.size() != roots.size()))
        return Error{where + std::to_string(key.rotations.size()) + " rotations and " +
                     std::to_string(key.root_translations.size()) + " root translations, the skeleton has " +
                     std::to_string(joints) + " joints and " + std::to_string(roots.size()) + " roots"};
      if (key.partial) {
        if (key.joints.empty() && key.root_translations.empty() && key.weights.empty())
          return Error{where + "a channel key of no channel"};
        if (key.rotations.size() != key.joints.size())
          return Error{where + std::to_string(key.rotations.size()) + " rotations for " +
                       std::to_string(key.joints.size()) + " joints"};
        if (!key.root_translations.empty() && key.root_translations.size() != roots.size())
          return Error{where + std::to_string(key.root_translations.size()) + " root translations, the skeleton has " +
                       std::to_string(roots.size()) + " roots"};
        for (size_t i = 0; i < key.joints.size(); ++i)
          if (key.joints[i] < 0 || key.joints[i] >= joints || (i > 0 && key.joints[i] <= key.joints[i - 1]))
            return Error{where + "joint " + std::to_string(key.joints[i]) +
                         " is out of range or out of order (the skeleton has " + std::to_string(joints) + " joints)"};
      }
      if (key.has_weights() && static_cast<int>(key.weights.size()) != rig.mesh.morph_channel_count())
        return Error{where + std::to_string(key.weights.size()) + " morph weights, the character has " +
                     std::to_string(rig.mesh.morph_channel_count())};
      if (k > 0 && !(key.time > t.keys[k - 1].time))
        return Error{out_name + ": take '" + t.name + "' key " + std::to_string(k) +
                     ": time does not increase"};
    }
  }

  AnimationExportReport report;
  std::vector<int> joint_node;
  auto content = take_export_content(rig, out_name, joint_node, report.repairs, report.decompressed);
  if (!content) return Error{content.error()};
  GltfBuilder& built = *content;
  json& doc = built.doc;
  const std::vector<Eigen::Quaterniond> fold = fold_rotations(doc, json_node_parents(doc), skel, joint_node);
  for (int j = 0; j < joints; ++j) matrix_to_trs(doc["nodes"][joint_node[j]]);
  std::vector<int> group_node;
  if (Status st = morph_group_nodes(rig, doc, out_name, group_node); !st) return Error{st.error()};

  if (!doc.contains("animations")) doc["animations"] = json::array();
  json& animations = doc["animations"];
  report.original_animations = static_cast<int>(animations.size());
  std::set<std::string> used;
  for (const json& a : animations) used.insert(a.value("name", ""));
  const double tol_rad = options.reduction_tolerance_degrees * std::numbers::pi / 180.0;
  const double tol_pos = options.reduction_translation_fraction * bind_diagonal(skel);
  const bool reduce = options.reduction_tolerance_degrees > 0;

  for (const Take& take : takes) {
    if (take.keys.empty()) continue;
    std::string name = take.name.empty() ? "take" : take.name;
    for (int n = 2; used.count(name); ++n)
      name = (take.name.empty() ? "take" : take.name) + " " + std::to_string(n);
    used.insert(name);
    report.animation_names.push_back(name);

    // Each channel is written at its own keys (a take's channel keys: each driven bone at its part's
    // samples); times as floats must stay strictly increasing: keys that collapse onto the channel's
    // previous one are dropped.
    auto channel_times = [&](int channel, std::vector<int>& source, std::vector<float>& times) {
      source.clear();
      times.clear();
      for (int k : channel_keys(take, channel)) {
        const float t = static_cast<float>(take.keys[k].time);
        if (!times.empty() && !(t > times.back())) continue;
        times.push_back(t);
        source.push_back(k);
      }
    };

    json channels = json::array(), samplers = json::array();
    std::map<std::vector<int>, int> time_accessors;  // take keys written -> input accessor
    auto add_channel = [&](int node, const char* path, const std::vector<int>& written,
                           const std::vector<float>& times, const std::vector<float>& values, int width,
                           size_t recorded) {
      auto it = time_accessors.find(written);
      const int input = it != time_accessors.end() ? it->second : built.add_float_accessor(times, 1, 0, true);
      time_accessors.emplace(written, input);
      samplers.push_back({{"input", input},
                          {"output", built.add_float_accessor(values, width, 0, false)},
                          {"interpolation", "LINEAR"}});
      channels.push_back(
          {{"sampler", static_cast<int>(samplers.size()) - 1}, {"target", {{"node", node}, {"path", path}}}});
      report.keys_recorded += static_cast<long long>(recorded);
      report.keys_written += static_cast<long long>(written.size());
    };
    // The kept entries of a channel's (source, times) and their times.
    auto kept_of = [](const std::vector<int>& kept, const std::vector<int>& source, const std::vector<float>& times,
                      std::vector<int>& written, std::vector<float>& written_times) {
      written.clear();
      written_times.clear();
      for (int i : kept) {
        written.push_back(source[i]);
        written_times.push_back(times[i]);
      }
    };

    std::vector<int> source, written;
    std::vector<float> times, written_times;
    std::vector<Eigen::Quaterniond> q;
    for (int j = 0; j < joints; ++j) {
      channel_times(j, source, times);
      const int n = static_cast<int>(source.size());
      if (n == 0) continue;  // never keyed in this take (its part sent nothing): the node keeps its pose
      const Eigen::Quaterniond undo = fold[j].conjugate();
      q.resize(n);
      for (int i = 0; i < n; ++i) {
        q[i] = (undo * *take.keys[source[i]].rotation_of(j)).normalized();
        if (i > 0) q[i] = quat_align(q[i], q[i - 1]);
      }
      std::vector<int> kept(n);
      for (int i = 0; i < n; ++i) kept[i] = i;
      if (reduce) {
        auto within = [&](int a, int b, int k) {
          const double u = (times[k] - times[a]) / static_cast<double>(times[b] - times[a]);
          return quat_angle(q[a].slerp(u, q[b]), q[k]) <= tol_rad;
        };
        kept = reduce_keys(n, within);
        for (size_t s = 0; s + 1 < kept.size(); ++s)
          for (int k = kept[s] + 1; k < kept[s + 1]; ++k) {
            const double u =
                (times[k] - times[kept[s]]) / static_cast<double>(times[kept[s + 1]] - times[kept[s]]);
            report.max_rotation_error_degrees =
                std::max(report.max_rotation_error_degrees,
                         quat_angle(q[kept[s]].slerp(u, q[kept[s + 1]]), q[k]) * 180.0 / std::numbers::pi);
          }
      }
      std::vector<float> values;
      values.reserve(kept.size() * 4);
      for (int i : kept)
        for (double c : {q[i].x(), q[i].y(), q[i].z(), q[i].w()}) values.push_back(static_cast<float>(c));
      kept_of(kept, source, times, written, written_times);
      add_channel(joint_node[j], "rotation", written, written_times, values, 4, source.size());
    }
    channel_times(kRootChannel, source, times);
    const int n = static_cast<int>(source.size());
    for (size_t r = 0; r < roots.size() && n > 0; ++r) {
      auto pos = [&](int i) { return take.keys[source[i]].root_translations[r]; };
      std::vector<int> kept(n);
      for (int i = 0; i < n; ++i) kept[i] = i;
      if (reduce) {
        auto within = [&](int a, int b, int k) {
          const double u = (times[k] - times[a]) / static_cast<double>(times[b] - times[a]);
          return ((1 - u) * pos(a) + u * pos(b) - pos(k)).norm() <= tol_pos;
        };
        kept = reduce_keys(n, within);
      }
      std::vector<float> values;
      for (int i : kept)
        for (int c = 0; c < 3; ++c) values.push_back(static_cast<float>(pos(i)[c]));
      kept_of(kept, source, times, written, written_times);
      add_channel(joint_node[roots[r]], "translation", written, written_times, values, 3, source.size());
    }
    // Morph weights: one "weights" channel per group, on the node that instances its mesh; the take's
    // weights key holds all #M channels, each group writes its own #T of them.
    channel_times(kWeightsChannel, source, times);
    const int nw = static_cast<int>(source.size());
    for (size_t g = 0; g < rig.mesh.morphs.size() && nw > 0; ++g) {
      const int first = first_morph_channel(rig.mesh.morphs, static_cast<int>(g));
      const int count = static_cast<int>(rig.mesh.morphs[g].targets.size());
      auto w = [&](int i, int t) { return static_cast<double>(take.keys[source[i]].weights[first + t]); };
      std::vector<int> kept(nw);
      for (int i = 0; i < nw; ++i) kept[i] = i;
      if (reduce) {
        auto within = [&](int a, int b, int k) {
          const double u = (times[k] - times[a]) / static_cast<double>(times[b] - times[a]);
          for (int t = 0; t < count; ++t)
            if (std::abs((1 - u) * w(a, t) + u * w(b, t) - w(k, t)) > options.reduction_weight_tolerance)
              return false;
          return true;
        };
        kept = reduce_keys(nw, within);
      }
      std::vector<float> values;
      values.reserve(kept.size() * count);
      for (int i : kept)
        for (int t = 0; t < count; ++t) values.push_back(static_cast<float>(w(i, t)));
      kept_of(kept, source, times, written, written_times);
      add_channel(group_node[g], "weights", written, written_times, values, 1, source.size());
    }
    json animation = {{"name", name}, {"channels", channels}, {"samplers", samplers}};
    if (!take.gaps.empty()) {  // stretches without genuine samples of a part (core/live/recorder.h TakeGap)
      json gaps = json::array();
      for (const TakeGap& g : take.gaps) gaps.push_back({{"start", g.start}, {"end", g.end}, {"parts", g.parts}});
      animation["extras"]["tangible_gaps"] = gaps;
    }
    animations.push_back(std::move(animation));
  }
  if (animations.empty()) doc.erase("animations");
  doc["asset"]["generator"] = options.generator;
  if (Status st = write_gltf(built, out_path, GltfBufferFile::kEmbedded); !st) return Error{st.error()};
  return report;
}

}  // namespace tangible::io
