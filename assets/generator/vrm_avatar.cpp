#include "vrm_avatar.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/gltf_write.h"
#include "io/vrm_humanoid.h"

namespace tangible::gen {

namespace {

using nlohmann::json;
using V = Eigen::Vector3d;

// 1 at the centre, 0 from distance 1 on, smooth in between.
double vrm_bump(double x) { return x < 1.0 ? (1 - x * x) * (1 - x * x) : 0.0; }

// The dancer's joint of each human bone (assets/generator/dancer.cpp names).
const std::vector<std::pair<HumanBone, std::string>>& dancer_bones() {
  static const std::vector<std::pair<HumanBone, std::string>> bones = {
      {HumanBone::kHips, "hips"},          {HumanBone::kSpine, "spine"},
      {HumanBone::kChest, "spine2"},       {HumanBone::kUpperChest, "chest"},
      {HumanBone::kNeck, "neck"},          {HumanBone::kHead, "head"},
      {HumanBone::kLeftShoulder, "clavicle_L"},   {HumanBone::kLeftUpperArm, "upper_arm_L"},
      {HumanBone::kLeftLowerArm, "forearm_L"},    {HumanBone::kLeftHand, "hand_L"},
      {HumanBone::kRightShoulder, "clavicle_R"},  {HumanBone::kRightUpperArm, "upper_arm_R"},
      {HumanBone::kRightLowerArm, "forearm_R"},   {HumanBone::kRightHand, "hand_R"},
      {HumanBone::kLeftUpperLeg, "thigh_L"},      {HumanBone::kLeftLowerLeg, "shin_L"},
      {HumanBone::kLeftFoot, "foot_L"},           {HumanBone::kLeftToes, "toe_L"},
      {HumanBone::kRightUpperLeg, "thigh_R"},     {HumanBone::kRightLowerLeg, "shin_R"},
      {HumanBone::kRightFoot, "foot_R"},          {HumanBone::kRightToes, "toe_R"}};
  return bones;
}

// Turns the rig 180 degrees about +Y (x -> -x, z -> -z): joint offsets (all rotations are identity in the
// generator's rigs), mesh positions, normals and blend-shape deltas.
Rig turned_around(Rig rig) {
  auto turn_rows = [](auto& rows) {
    if (rows.rows() == 0) return;
    rows.col(0) *= -1;
    rows.col(2) *= -1;
  };
  for (std::vector<Trs>* locals : {&rig.skeleton.bind_local, &rig.skeleton.default_local})
    for (Trs& t : *locals) {
      t.translation.x() *= -1;
      t.translation.z() *= -1;
    }
  turn_rows(rig.mesh.positions);
  turn_rows(rig.mesh.normals);
  for (MorphGroup& g : rig.mesh.morphs)
    for (MorphTarget& t : g.targets) {
      turn_rows(t.position_deltas);
      turn_rows(t.normal_deltas);
    }
  return rig;
}

}  // namespace

Creature make_vrm_dancer() {
  Creature c = make_dancer();
  c.name = "dancer_vrm";
  c.clips.clear();
  const int skin = 0;  // the dancer's first part
  c.morphs.push_back({"mouth open", [=](const V& p, int part) {
    if (part != skin || p.z() < 0.05) return V(0, 0, 0);
    return V(0, -0.018 * vrm_bump((p - V(0, 1.64, 0.10)).norm() / 0.04), 0);
  }});
  c.morphs.push_back({"smile", [=](const V& p, int part) {
    if (part != skin || p.z() < 0.05) return V(0, 0, 0);
    double w = 0;
    for (double s : {-1.0, 1.0}) w = std::max(w, vrm_bump((p - V(s * 0.035, 1.655, 0.095)).norm() / 0.03));
    return V(0, 0.009 * w, 0);
  }});
  return c;
}

Status write_vrm_avatar(const Rig& source, bool vrm0, const std::string& path, const io::ExportOptions& options) {
  const Rig rig = vrm0 ? turned_around(source) : source;
  const std::string name = std::filesystem::path(path).filename().string();
  auto built = io::build_rig_gltf(rig, name, options);
  if (!built) return Error{built.error()};
  json& doc = built->doc;
  // The node and mesh holding the blend shapes (build_rig_gltf: one node per morph group, named after it).
  int morph_node = -1;
  for (size_t n = 0; n < doc["nodes"].size(); ++n)
    if (doc["nodes"][n].contains("mesh") && doc["meshes"][doc["nodes"][n]["mesh"].get<size_t>()]["primitives"][0].contains("targets"))
      morph_node = static_cast<int>(n);
  if (morph_node < 0) return Error{name + ": the avatar has no blend shapes for its expressions"};
  const int morph_mesh = doc["nodes"][morph_node]["mesh"].get<int>();
  const int mouth = 0, smile = 1;  // make_vrm_dancer's target order

  json meta_authors = json::array({"Tangible"});
  if (!vrm0) {
    json bones = json::object();
    for (const auto& [bone, joint] : dancer_bones())
      bones[std::string(io::vrm1_bone_name(bone))] = {{"node", rig.skeleton.find_name(joint)}};
    auto expression = [&](int target) {
      return json{{"morphTargetBinds", json::array({{{"node", morph_node}, {"index", target}, {"weight", 1.0}}})},
                  {"isBinary", false}};
    };
    doc["extensions"]["VRMC_vrm"] = {
        {"specVersion", "1.0"},
        {"meta",
         {{"name", "Tangible dancer"},
          {"version", "1"},
          {"authors", meta_authors},
          {"copyrightInformation", options.copyright},
          {"licenseUrl", "https://vrm.dev/licenses/1.0/"},
          {"avatarPermission", "everyone"},
          {"commercialUsage", "corporation"},
          {"creditNotation", "unnecessary"},
          {"allowRedistribution", true},
          {"modification", "allowModificationRedistribution"}}},
        {"humanoid", {{"humanBones", bones}}},
        {"expressions", {{"preset", {{"aa", expression(mouth)}, {"happy", expression(smile)}}}}}};
    doc["extensionsUsed"] = json::array({"VRMC_vrm"});
  } else {
    json bones = json::array();
    for (const auto& [bone, joint] : dancer_bones())
      bones.push_back({{"bone", std::string(io::vrm0_bone_name(bone))},
                       {"node", rig.skeleton.find_name(joint)},
                       {"useDefaultValues", true}});
    auto group = [&](const char* group_name, const char* preset, int target) {
      return json{{"name", group_name},
                  {"presetName", preset},
                  {"binds", json::array({{{"mesh", morph_mesh}, {"index", target}, {"weight", 100}}})},
                  {"materialValues", json::array()},
                  {"isBinary", false}};
    };
    doc["extensions"]["VRM"] = {
        {"specVersion", "0.0"},
        {"exporterVersion", options.generator},
        {"meta",
         {{"title", "Tangible dancer"},
          {"version", "1"},
          {"author", "Tangible"},
          {"allowedUserName", "Everyone"},
          {"violentUssageName", "Disallow"},
          {"sexualUssageName", "Disallow"},
          {"commercialUssageName", "Allow"},
          {"licenseName", "CC0"}}},
        {"humanoid", {{"humanBones", bones}}},
        {"blendShapeMaster", {{"blendShapeGroups", json::array({group("A", "a", mouth), group("Joy", "joy", smile)})}}}};
    doc["extensionsUsed"] = json::array({"VRM"});
  }
  auto bytes = io::gltf_glb_bytes(*built, name);
  if (!bytes) return Error{bytes.error()};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
    if (!f) return Error{name + ": could not be written"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{name + ": could not be written (" + ec.message() + ")"};
  return {};
}

}  // namespace tangible::gen
