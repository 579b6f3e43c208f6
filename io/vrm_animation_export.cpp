#include "io/vrm_animation_export.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <numbers>

#include "core/rig/forward_kinematics.h"
#include "io/gltf_builder.h"
#include "io/gltf_document.h"
#include "io/gltf_write.h"
#include "io/keyframe_reduction.h"
#include "io/vrm_expressions.h"
#include "io/vrm_humanoid.h"

namespace tangible::io {

namespace {

using nlohmann::json;

constexpr int kMaxSpan = 256;  // keys, see reduce_keys

// World rotations (#J) and positions (#J) of a local pose.
void vrma_world(const Skeleton& s, const Pose& pose, std::vector<Eigen::Quaterniond>& rotation,
                std::vector<Eigen::Vector3d>& position) {
  Matrix4dVector world;
  forward_kinematics(s, pose, world);
  rotation.resize(world.size());
  position.resize(world.size());
  for (size_t j = 0; j < world.size(); ++j) {
    const Trs t = decompose(world[j]);
    rotation[j] = t.rotation.normalized();
    position[j] = world[j].block<3, 1>(0, 3);
  }
}

// VRM 1.0's name of a VRM 0.x preset ("a" -> "aa", "joy" -> "happy"); other names unchanged.
std::string vrm1_expression_name(const std::string& name) {
  static const std::map<std::string, std::string> kVrm0 = {{"a", "aa"},
                                                           {"i", "ih"},
                                                           {"u", "ou"},
                                                           {"e", "ee"},
                                                           {"o", "oh"},
                                                           {"joy", "happy"},
                                                           {"sorrow", "sad"},
                                                           {"fun", "relaxed"},
                                                           {"blink_l", "blinkLeft"},
                                                           {"blink_r", "blinkRight"},
                                                           {"lookup", "lookUp"},
                                                           {"lookdown", "lookDown"},
                                                           {"lookleft", "lookLeft"},
                                                           {"lookright", "lookRight"}};
  const auto it = kVrm0.find(name);
  return it == kVrm0.end() ? name : it->second;
}

// The expressions of the character's VRM file that are one blend shape each (a single bind: the ones the
// mapping lists by name), as (name, preset, channel, bind weight); empty when the file has none or cannot
// be read again.
struct DrivenExpression {
  std::string name;
  bool preset = false;
  int channel = -1;
  float weight = 1.0f;
};
std::vector<DrivenExpression> single_bind_expressions(const Rig& rig) {
  std::vector<DrivenExpression> out;
  if (rig.source_path.empty() || rig.mesh.morph_channel_count() == 0) return out;
  auto doc = load_gltf_document(rig.source_path);
  if (!doc) return out;
  auto expressions = read_vrm_expressions(doc->json, rig.mesh.morphs, doc->filename);
  if (!expressions) return out;
  for (const VrmExpression& e : *expressions)
    if (e.channels.size() == 1 && e.channels[0].second > 0)
      out.push_back({vrm1_expression_name(e.name), e.preset, e.channels[0].first, e.channels[0].second});
  return out;
}

}  // namespace

Result<VrmAnimationExportReport> export_vrm_animation(const Rig& rig, const Take& take,
                                                      const std::string& out_path,
                                                      const VrmAnimationExportOptions& options) {
  const std::string name = std::filesystem::path(out_path).filename().string();
  const Skeleton& s = rig.skeleton;
  const HumanoidMap& map = rig.humanoid;
  if (!map.is_humanoid()) return Error{name + ": the character is not a humanoid (no humanoid map)"};
  if (map.joint(HumanBone::kHips) < 0) return Error{name + ": the humanoid map has no hips"};
  if (take.keys.empty()) return Error{name + ": take '" + take.name + "' has no keys"};
  const int joints = s.joint_count();
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (map.joints[b] >= joints)
      return Error{name + ": human bone " + std::string(vrm1_bone_name(static_cast<HumanBone>(b))) +
                   " is joint " + std::to_string(map.joints[b]) + ", the skeleton has " +
                   std::to_string(joints)};
  // VRM 0.x avatars face -Z: turned half a turn about +Y into VRM 1.0's frame (x -> -x, z -> -z).
  const bool turn = map.source == HumanoidSource::kVrm0;
  auto turn_q = [&](const Eigen::Quaterniond& q) {
    return turn ? Eigen::Quaterniond(q.w(), -q.x(), q.y(), -q.z()) : q;
  };
  auto turn_p = [&](const Eigen::Vector3d& p) { return turn ? Eigen::Vector3d(-p.x(), p.y(), -p.z()) : p; };

  // The bones written (eyes go to lookAt in VRMA; not written) and each one's nearest mapped ancestor.
  std::vector<int> bone_of_joint(joints, -1);
  std::vector<int> bones;
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const auto bone = static_cast<HumanBone>(b);
    if (map.joints[b] < 0 || bone == HumanBone::kLeftEye || bone == HumanBone::kRightEye) continue;
    bone_of_joint[map.joints[b]] = b;
  }
  for (int j = 0; j < joints; ++j)
    if (bone_of_joint[j] >= 0) bones.push_back(j);  // joint order: parents before children
  std::vector<int> parent_bone_joint(joints, -1);
  for (int j : bones) {
    int p = s.parents[j];
    while (p >= 0 && bone_of_joint[p] < 0) p = s.parents[p];
    parent_bone_joint[j] = p;
  }

  const Pose rest = default_pose(s);
  std::vector<Eigen::Quaterniond> rest_rotation;
  std::vector<Eigen::Vector3d> rest_position;
  vrma_world(s, rest, rest_rotation, rest_position);

  GltfBuilder built;
  json& doc = built.doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", options.generator}};
  json nodes = json::array(), scene_nodes = json::array(), human_bones = json::object();
  std::vector<int> node_of_joint(joints, -1);
  for (size_t i = 0; i < bones.size(); ++i) node_of_joint[bones[i]] = static_cast<int>(i);
  for (int j : bones) {
    const int p = parent_bone_joint[j];
    const Eigen::Vector3d offset =
        turn_p(rest_position[j] - (p >= 0 ? rest_position[p] : Eigen::Vector3d::Zero()));
    json node = {{"name", s.names[j]}, {"translation", {offset.x(), offset.y(), offset.z()}}};
    nodes.push_back(node);
    if (p < 0)
      scene_nodes.push_back(node_of_joint[j]);
    else {
      json& parent = nodes[node_of_joint[p]];
      if (!parent.contains("children")) parent["children"] = json::array();
      parent["children"].push_back(node_of_joint[j]);
    }
    human_bones[std::string(vrm1_bone_name(static_cast<HumanBone>(bone_of_joint[j])))] = {
        {"node", node_of_joint[j]}};
  }
  doc["nodes"] = nodes;
  doc["scenes"] = json::array({{{"nodes", scene_nodes}}});
  doc["scene"] = 0;
  doc["extensionsUsed"] = json::array({"VRMC_vrm_animation"});
  doc["extensions"]["VRMC_vrm_animation"] = {{"specVersion", "1.0"},
                                             {"humanoid", {{"humanBones", human_bones}}}};

  // Key times: the take's, as strictly increasing floats.
  std::vector<double> times;
  std::vector<float> times_f;
  for (const TakeKey& k : take.keys) {
    const float t = static_cast<float>(k.time);
    if (!times_f.empty() && !(t > times_f.back())) continue;
    times.push_back(k.time);
    times_f.push_back(t);
  }
  const size_t nb = bones.size();
  const size_t nk = times.size();
  std::vector<std::vector<Eigen::Quaterniond>> rotations(nb, std::vector<Eigen::Quaterniond>(nk));
  std::vector<Eigen::Vector3d> hips_translation(nk);
  // Expressions the take drives: each single-bind expression's value (its blend shape's weight over the
  // bind's weight, in [0, 1]) at every key; written when it leaves 0 at some key.
  const bool has_weights = take.morph_count > 0 && take.morph_count == rig.mesh.morph_channel_count();
  const std::vector<DrivenExpression> expressions =
      has_weights ? single_bind_expressions(rig) : std::vector<DrivenExpression>{};
  std::vector<std::vector<float>> expression_values(expressions.size(), std::vector<float>(nk, 0.0f));
  std::vector<float> weights;
  const int hips = map.joint(HumanBone::kHips);
  Pose pose = rest;
  std::vector<Eigen::Quaterniond> local_rotations, world_rotation;
  std::vector<Eigen::Vector3d> root_translations, world_position;
  const std::vector<int> roots = s.roots();
  for (size_t k = 0; k < nk; ++k) {
    local_rotations.clear();
    root_translations.clear();
    for (int j = 0; j < joints; ++j) local_rotations.push_back(s.default_local[j].rotation);
    for (int r : roots) root_translations.push_back(s.default_local[r].translation);
    weights.assign(has_weights ? take.morph_count : 0, 0.0f);
    sample_take(take, times[k], local_rotations, root_translations, has_weights ? &weights : nullptr);
    for (size_t e = 0; e < expressions.size(); ++e)
      expression_values[e][k] =
          std::clamp(weights[expressions[e].channel] / expressions[e].weight, 0.0f, 1.0f);
    for (int j = 0; j < joints; ++j) pose.local[j].rotation = local_rotations[j].normalized();
    for (size_t r = 0; r < roots.size() && r < root_translations.size(); ++r)
      pose.local[roots[r]].translation = root_translations[r];
    vrma_world(s, pose, world_rotation, world_position);
    for (size_t i = 0; i < nb; ++i) {
      const int j = bones[i], p = parent_bone_joint[j];
      const Eigen::Quaterniond d = world_rotation[j] * rest_rotation[j].conjugate();
      const Eigen::Quaterniond dp =
          p >= 0 ? world_rotation[p] * rest_rotation[p].conjugate() : Eigen::Quaterniond::Identity();
      Eigen::Quaterniond q = turn_q((dp.conjugate() * d).normalized());
      if (k > 0 && q.dot(rotations[i][k - 1]) < 0) q.coeffs() *= -1;
      rotations[i][k] = q;
    }
    hips_translation[k] = turn_p(world_position[hips]);
  }

  VrmAnimationExportReport report;
  const bool reduce = options.reduction_tolerance_degrees > 0;
  const double tol_rad = options.reduction_tolerance_degrees * std::numbers::pi / 180.0;
  const double tol_pos = options.reduction_translation_fraction * bind_diagonal(s);
  auto u_of = [&](int a, int b, int k) {
    return (times_f[k] - times_f[a]) / static_cast<double>(times_f[b] - times_f[a]);
  };
  std::vector<int> all(nk);
  for (size_t k = 0; k < nk; ++k) all[k] = static_cast<int>(k);
  // One input accessor per distinct set of kept keys (all keys: shared by every unreduced channel).
  std::map<std::vector<int>, int> inputs;
  auto input_of = [&](const std::vector<int>& kept) {
    auto it = inputs.find(kept);
    if (it != inputs.end()) return it->second;
    std::vector<float> t;
    t.reserve(kept.size());
    for (int k : kept) t.push_back(times_f[k]);
    return inputs[kept] = built.add_float_accessor(t, 1, 0, true);
  };
  json samplers = json::array(), channels = json::array();
  auto add_channel = [&](const std::vector<int>& kept, std::vector<float> values, int width, int node,
                         const char* path) {
    samplers.push_back({{"input", input_of(kept)},
                        {"output", built.add_float_accessor(values, width, 0, false)},
                        {"interpolation", "LINEAR"}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
    report.keys_written += static_cast<long long>(kept.size());
  };
  for (size_t i = 0; i < nb; ++i) {
    const std::vector<Eigen::Quaterniond>& q = rotations[i];
    std::vector<int> kept = all;
    if (reduce) {
      // A bone the take does not move: its two end keys. Otherwise segments of at most kMaxSpan keys (a
      // 2-minute take has ~20,000 keys per channel).
      bool still = true;
      for (size_t k = 1; k < nk && still; ++k) still = quat_angle(q[0], q[k]) <= 0.5 * tol_rad;
      kept = still && nk > 1 ? std::vector<int>{0, static_cast<int>(nk) - 1}
                             : reduce_keys(
                                   static_cast<int>(nk),
                                   [&](int a, int b, int k) {
                                     return quat_angle(q[a].slerp(u_of(a, b, k), q[b]), q[k]) <= tol_rad;
                                   },
                                   kMaxSpan);
      for (size_t m = 0; m + 1 < kept.size(); ++m)
        for (int k = kept[m] + 1; k < kept[m + 1]; ++k)
          report.max_rotation_error_degrees =
              std::max(report.max_rotation_error_degrees,
                       quat_angle(q[kept[m]].slerp(u_of(kept[m], kept[m + 1], k), q[kept[m + 1]]), q[k]) *
                           180.0 / std::numbers::pi);
    }
    std::vector<float> values;
    values.reserve(kept.size() * 4);
    for (int k : kept)
      for (double c : {q[k].x(), q[k].y(), q[k].z(), q[k].w()}) values.push_back(static_cast<float>(c));
    add_channel(kept, std::move(values), 4, node_of_joint[bones[i]], "rotation");
  }
  std::vector<int> kept = all;
  if (reduce)
    kept = reduce_keys(
        static_cast<int>(nk),
        [&](int a, int b, int k) {
          const double u = u_of(a, b, k);
          return ((1 - u) * hips_translation[a] + u * hips_translation[b] - hips_translation[k]).norm() <=
                 tol_pos;
        },
        kMaxSpan);
  std::vector<float> values;
  for (int k : kept)
    for (double c : {hips_translation[k].x(), hips_translation[k].y(), hips_translation[k].z()})
      values.push_back(static_cast<float>(c));
  add_channel(kept, std::move(values), 3, node_of_joint[hips], "translation");
  // VRMC_vrm_animation expressions: a node per driven expression, its value as the node's translation.x
  // (y and z 0), under expressions.preset or .custom by name.
  json expression_map = json::object();
  for (size_t e = 0; e < expressions.size(); ++e) {
    const std::vector<float>& v = expression_values[e];
    if (std::none_of(v.begin(), v.end(), [](float x) { return x > 1e-6f; })) continue;
    const int node = static_cast<int>(doc["nodes"].size());
    doc["nodes"].push_back({{"name", "expression " + expressions[e].name}});
    doc["scenes"][0]["nodes"].push_back(node);
    expression_map[expressions[e].preset ? "preset" : "custom"][expressions[e].name] = {{"node", node}};
    std::vector<int> kept_e = all;
    if (reduce)
      kept_e = reduce_keys(
          static_cast<int>(nk),
          [&](int a, int b, int k) {
            const double u = u_of(a, b, k);
            return std::abs((1 - u) * v[a] + u * v[b] - v[k]) <= 1e-4;
          },
          kMaxSpan);
    std::vector<float> xyz;
    for (int k : kept_e) xyz.insert(xyz.end(), {v[k], 0.0f, 0.0f});
    add_channel(kept_e, std::move(xyz), 3, node, "translation");
    ++report.expressions;
  }
  if (!expression_map.empty()) doc["extensions"]["VRMC_vrm_animation"]["expressions"] = expression_map;
  doc["animations"] = json::array(
      {{{"name", take.name.empty() ? "take" : take.name}, {"samplers", samplers}, {"channels", channels}}});
  if (Status st = write_gltf(built, out_path); !st) return Error{st.error()};
  report.bones = static_cast<int>(nb);
  report.keys = static_cast<int>(nk);
  report.channels = static_cast<int>(channels.size());
  return report;
}

}  // namespace tangible::io
