// `tangible info FILE [--json]`: what the importer made of a rigged glTF character: joints (deforming /
// control), roots, mesh, blend shapes (morph groups, their targets and default weights), clips with
// keyframes, durations and whether they animate blend shapes, the humanoid map (its source and the missing
// human bones; --json: "humanoid": {"source", "bones": {VRM bone name: glTF node}, "missing_required"}),
// sample poses (and where they come from without --poses: "default_poses" "clips" | "library" | "none") and
// the fixes applied. A file that cannot be loaded gives one line on stderr and exit status 1.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "app/command.h"
#include "io/gltf_import.h"
#include "io/vrm_humanoid.h"

namespace tangible::app {

int run_info_command(const std::string& file, bool json);  // defined below the registration

namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
};

int count_deforming(const Skeleton& s) {
  int n = 0;
  for (uint8_t d : s.deforming) n += d ? 1 : 0;
  return n;
}

// The human bones a map lacks: the required ones by name, the optional ones counted (fingers as a group).
struct MissingBones {
  std::vector<std::string> required, optional;
  int fingers = 0;
  int mapped = 0;
};

MissingBones missing_bones(const HumanoidMap& map) {
  MissingBones m;
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const auto bone = static_cast<HumanBone>(b);
    if (map.joint(bone) >= 0) {
      ++m.mapped;
      continue;
    }
    if (human_bone_required(bone))
      m.required.emplace_back(io::vrm1_bone_name(bone));
    else if (bone >= HumanBone::kLeftThumbMetacarpal)
      ++m.fingers;
    else
      m.optional.emplace_back(io::vrm1_bone_name(bone));
  }
  return m;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

nlohmann::json humanoid_json(const Rig& rig) {
  const HumanoidMap& map = rig.humanoid;
  nlohmann::json bones = nlohmann::json::object();
  for (int b = 0; b < kHumanBoneCount && map.is_humanoid(); ++b)
    if (const int j = map.joints[b]; j >= 0)
      bones[std::string(io::vrm1_bone_name(static_cast<HumanBone>(b)))] = rig.skeleton.gltf_nodes[j];
  const MissingBones m = missing_bones(map);
  return {{"source", std::string(humanoid_source_name(map.source))},
          {"bones", bones},
          {"missing_required", map.is_humanoid() ? m.required : std::vector<std::string>{}}};
}

void print_humanoid(const Rig& rig) {
  const HumanoidMap& map = rig.humanoid;
  if (!map.is_humanoid()) {
    std::printf("  humanoid      none (not recognised as a humanoid)\n");
    return;
  }
  const char* how = map.source == HumanoidSource::kVrm1   ? "VRM 1.0 humanoid (VRMC_vrm)"
                    : map.source == HumanoidSource::kVrm0 ? "VRM 0.x humanoid (VRM)"
                    : map.source == HumanoidSource::kNames
                        ? "recognised from bone names"
                        : "recognised from the skeleton's tree (no usable names)";
  const MissingBones m = missing_bones(map);
  std::printf("  humanoid      %s: %d of %d human bones\n", how, m.mapped, kHumanBoneCount);
  std::printf("    missing     required: %s; optional: %s%s%d finger bones\n",
              m.required.empty() ? "none" : joined(m.required).c_str(), joined(m.optional).c_str(),
              m.optional.empty() ? "" : ", ", m.fingers);
}

std::string root_names(const Skeleton& s) {
  std::string out;
  for (int r : s.roots()) out += (out.empty() ? "" : ", ") + s.names[r];
  return out;
}

nlohmann::json to_json(const Rig& rig) {
  const Skeleton& s = rig.skeleton;
  nlohmann::json j;
  j["file"] = rig.source_path;
  j["joints"] = s.joint_count();
  j["deforming"] = count_deforming(s);
  j["control"] = s.joint_count() - count_deforming(s);
  nlohmann::json roots = nlohmann::json::array(), control = nlohmann::json::array();
  for (int r : s.roots()) roots.push_back({{"name", s.names[r]}, {"node", s.gltf_nodes[r]}});
  for (int i = 0; i < s.joint_count(); ++i)
    if (!s.deforming[i]) control.push_back(s.names[i]);
  j["roots"] = roots;
  j["control_joints"] = control;
  j["mesh_parts"] = rig.mesh.parts.size();
  j["vertices"] = rig.mesh.vertex_count();
  j["triangles"] = rig.mesh.triangle_count();
  j["morph_only"] = rig.report.morph_only;
  nlohmann::json morphs = nlohmann::json::array();
  for (const MorphGroup& g : rig.mesh.morphs) {
    nlohmann::json targets = nlohmann::json::array();
    for (size_t k = 0; k < g.targets.size(); ++k)
      targets.push_back({{"name", g.targets[k].name},
                         {"default_weight", k < g.default_weights.size() ? g.default_weights[k] : 0.0f},
                         {"normals", g.targets[k].normal_deltas.rows() > 0}});
    morphs.push_back(
        {{"name", g.name}, {"node", g.gltf_node}, {"vertices", g.vertex_count}, {"targets", targets}});
  }
  j["blend_shapes"] = morphs;
  nlohmann::json clips = nlohmann::json::array();
  for (const Clip& c : rig.clips)
    clips.push_back({{"name", c.name},
                     {"keyframes", c.key_times.size()},
                     {"duration", c.duration},
                     {"tracks", c.tracks.size()},
                     {"weight_tracks", c.weight_tracks.size()}});
  j["clips"] = clips;
  j["humanoid"] = humanoid_json(rig);
  j["sample_poses"] = rig.samples.size();
  // Where reduce and the other commands take the sample poses from without --poses (io/sample_pose_source.h).
  j["default_poses"] = !rig.samples.empty() ? "clips" : rig.humanoid.is_humanoid() ? "library" : "none";
  const ImportReport& r = rig.report;
  j["fixes"] = {{"renormalised_weights", r.renormalised_weights},
                {"dropped_duplicate_poses", r.dropped_duplicate_poses},
                {"computed_normals", r.computed_normals},
                {"rigid_mesh_vertices", r.rigid_mesh_vertices},
                {"bind_vs_default_joints", r.bind_vs_default_joints},
                {"bind_vs_default_max_angle_deg", r.bind_vs_default_max_angle * 180.0 / std::numbers::pi}};
  j["notes"] = r.notes;
  return j;
}

void print_text(const Rig& rig) {
  const Skeleton& s = rig.skeleton;
  const int deforming = count_deforming(s);
  std::printf("%s\n", rig.source_path.c_str());
  std::printf("  joints        %d (%d deforming, %d control)\n", s.joint_count(), deforming,
              s.joint_count() - deforming);
  std::printf("  roots         %zu: %s\n", s.roots().size(), root_names(s).c_str());
  std::printf("  mesh          %zu parts, %d vertices, %d triangles\n", rig.mesh.parts.size(),
              rig.mesh.vertex_count(), rig.mesh.triangle_count());
  if (!rig.mesh.morphs.empty()) {
    std::printf(
        "  blend shapes  %d on %zu mesh%s%s\n", rig.mesh.morph_channel_count(), rig.mesh.morphs.size(),
        rig.mesh.morphs.size() == 1 ? "" : "es",
        rig.report.morph_only ? " (no skin: blend shapes only, driven by free joints or sliders)" : "");
    for (const MorphGroup& g : rig.mesh.morphs) {
      std::string names;
      for (const MorphTarget& t : g.targets) names += (names.empty() ? "" : ", ") + t.name;
      std::printf("    %-24s %5d vertices: %s\n", g.name.c_str(), g.vertex_count, names.c_str());
    }
  }
  std::printf("  clips         %zu\n", rig.clips.size());
  for (const Clip& c : rig.clips)
    std::printf("    %-40s %4zu keyframes %8.3f s%s\n", c.name.c_str(), c.key_times.size(), c.duration,
                c.weight_tracks.empty() ? "" : "  (animates blend shapes)");
  print_humanoid(rig);
  const ImportReport& r = rig.report;
  std::printf("  sample poses  %zu (%d near-duplicates dropped)\n", rig.samples.size(),
              r.dropped_duplicate_poses);
  if (rig.samples.empty())
    std::printf("                %s\n",
                rig.humanoid.is_humanoid()
                    ? "none in the file: the built-in humanoid library is used (--poses FILE "
                      "for another file's clips)"
                    : "none in the file: give it some with --poses FILE or in the Pose tab");
  std::printf("  fixes         %d vertices with renormalised weights, %d computed normals\n",
              r.renormalised_weights, r.computed_normals);
  if (r.rigid_mesh_vertices)
    std::printf("  rigid         %d vertices of meshes parented to joints\n", r.rigid_mesh_vertices);
  for (const std::string& note : r.notes) std::printf("  note          %s\n", note.c_str());
}

const RegisterCommand register_info{
    {"info", "Summarise a rigged glTF character (joints, mesh, humanoid map, clips, fixes)",
     [](CLI::App& cmd) -> Runner {
       auto opts = std::make_shared<InfoOptions>();
       cmd.add_option("file", opts->file, "Character (.glb, .gltf or .vrm)")->required();
       cmd.add_flag("--json", opts->json, "Print JSON instead of text");
       return [opts] { return run_info_command(opts->file, opts->json); };
     }}};

}  // namespace

int run_info_command(const std::string& file, bool json) {
  auto rig = io::import_gltf(file);
  if (!rig) {
    std::fprintf(stderr, "tangible: error: %s\n", rig.error().c_str());
    return 1;
  }
  if (json)
    std::printf("%s\n", to_json(rig.value()).dump(1).c_str());
  else
    print_text(rig.value());
  return 0;
}

}  // namespace tangible::app
