// build_rig_gltf with blend shapes: rigs whose morph data glTF cannot hold are refused naming the element; a
// generated rig with two morph groups is written as one mesh node per group plus one for the rest, with
// targets, default weights, target names and "weights" channels that read back (raw accessors) as the rig's;
// the file passes the Khronos validator and Blender imports the groups as shape keys and the weight tracks as
// shape-key animation.
#include <nlohmann/json.hpp>

#include "blender_support.h"
#include "gltf_morph_rig.h"
#include "gltf_validator_support.h"
#include "io/gltf_accessor.h"
#include "io/gltf_document.h"
#include "io/gltf_export.h"
#include "test_support.h"

using namespace tangible;
using Catch::Matchers::Contains;

namespace {

std::string morph_export_error(const Rig& rig) {
  auto bytes = io::export_glb_bytes(rig, "face.glb");
  REQUIRE_FALSE(bytes.ok());
  CHECK(bytes.error().rfind("face.glb: ", 0) == 0);
  return bytes.error();
}

io::GltfDocument morph_document(const std::vector<uint8_t>& bytes) {
  auto doc = io::load_gltf_document_from_memory(bytes, "face.glb", "");
  INFO(doc.error());
  REQUIRE(doc.ok());
  return std::move(doc.value());
}

std::vector<double> morph_accessor_values(const io::GltfDocument& doc, int accessor) {
  auto data = io::read_accessor(doc, accessor, "test");
  INFO(data.error());
  REQUIRE(data.ok());
  return data->values;
}

}  // namespace

TEST_CASE("build_rig_gltf refuses morph data glTF cannot hold, naming the element", "[io][export][morph]") {
  SECTION("a part whose triangles use two groups") {
    Rig rig = test::make_morph_rig();
    rig.mesh.indices[rig.mesh.parts[1].first_index] = 16;  // a head triangle reaches a tail vertex
    CHECK_THAT(morph_export_error(rig), Contains("mesh: parts/1 (head): its triangles use two morph groups"));
  }
  SECTION("deltas of the wrong row count") {
    Rig rig = test::make_morph_rig();
    rig.mesh.morphs[1].targets[1].position_deltas.conservativeResize(7, 3);
    CHECK_THAT(morph_export_error(rig),
               Contains("mesh: morphs/1 (Tail) targets/1 (Wag): 7 position and 0 normal delta rows for 8 vertices"));
  }
  SECTION("overlapping groups") {
    Rig rig = test::make_morph_rig();
    rig.mesh.morphs[1].first_vertex = 12;
    CHECK_THAT(morph_export_error(rig), Contains("mesh: morphs/1 (Tail): vertices 12 + 8"));
  }
  SECTION("default weights of the wrong length") {
    Rig rig = test::make_morph_rig();
    rig.mesh.morphs[0].default_weights = {0.5f};
    CHECK_THAT(morph_export_error(rig), Contains("mesh: morphs/0 (Head): 1 default weights for 3 targets"));
  }
  SECTION("two targets of a group with one name") {
    Rig rig = test::make_morph_rig();
    rig.mesh.morphs[0].targets[2].name = "Smile";
    CHECK_THAT(morph_export_error(rig), Contains("morphs/0 (Head) targets/2 (Smile): the name is used twice"));
  }
  SECTION("a group no triangle uses") {
    Rig rig = test::make_morph_rig();
    rig.mesh.parts.pop_back();  // the tail part
    rig.mesh.indices.resize(rig.mesh.parts.back().first_index + rig.mesh.parts.back().index_count);
    CHECK_THAT(morph_export_error(rig), Contains("mesh: morphs/1 (Tail): no triangle uses its vertices"));
  }
  SECTION("a weight track on a missing group") {
    Rig rig = test::make_morph_rig();
    rig.clips[1].weight_tracks[0].group = 2;
    CHECK_THAT(morph_export_error(rig), Contains("clips/1 (blink) weight_tracks/0: morph group 2 out of range"));
  }
  SECTION("weight values that are not keys x targets") {
    Rig rig = test::make_morph_rig();
    rig.clips[0].weight_tracks[1].values.pop_back();  // CUBICSPLINE: 3 x 3 keys x 2 targets = 18
    CHECK_THAT(morph_export_error(rig), Contains("clips/0 (talk) weight_tracks/1: 17 values for 3 keys of 2 targets"));
  }
  SECTION("weight track times not increasing") {
    Rig rig = test::make_morph_rig();
    rig.clips[0].weight_tracks[0].times[2] = 0.25;
    CHECK_THAT(morph_export_error(rig), Contains("weight_tracks/0: times are not strictly increasing at key 2"));
  }
}

TEST_CASE("build_rig_gltf writes morph groups as mesh nodes with targets, names, weights and channels",
          "[io][export][morph]") {
  const Rig rig = test::make_morph_rig();
  auto bytes = io::export_glb_bytes(rig, "face.glb");
  INFO(bytes.error());
  REQUIRE(bytes.ok());
  const io::GltfDocument doc = morph_document(*bytes);
  const nlohmann::json& j = doc.json;
  // Nodes 0, 1: the joints; then body, Head, Tail in vertex order, all skinned by the one skin.
  REQUIRE(j["nodes"].size() == 5);
  REQUIRE(j["meshes"].size() == 3);
  const char* mesh_names[3] = {"body", "Head", "Tail"};
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json& node = j["nodes"][2 + k];
    CHECK(node["name"] == mesh_names[k]);
    CHECK(node["mesh"] == k);
    CHECK(node["skin"] == 0);
    CHECK(j["meshes"][k]["name"] == mesh_names[k]);
  }
  CHECK_FALSE(j["meshes"][0]["primitives"][0].contains("targets"));
  CHECK_FALSE(j["meshes"][0].contains("weights"));
  for (int g = 0; g < 2; ++g) {
    INFO("group " << g);
    const MorphGroup& group = rig.mesh.morphs[g];
    const nlohmann::json& mesh = j["meshes"][1 + g];
    std::vector<std::string> names;
    for (const MorphTarget& t : group.targets) names.push_back(t.name);
    CHECK(mesh["extras"]["targetNames"].get<std::vector<std::string>>() == names);
    const std::vector<float> defaults =
        group.default_weights.empty() ? std::vector<float>(group.targets.size(), 0.0f) : group.default_weights;
    CHECK(mesh["weights"].get<std::vector<float>>() == defaults);
    const nlohmann::json& prim = mesh["primitives"][0];
    REQUIRE(prim["targets"].size() == group.targets.size());
    // The primitive's vertices are the group's, in order (its part uses exactly them).
    const int count = doc.model.accessors[prim["attributes"]["POSITION"].get<int>()].count;
    REQUIRE(count == group.vertex_count);
    for (size_t k = 0; k < group.targets.size(); ++k) {
      const MorphTarget& t = group.targets[k];
      const int pa = prim["targets"][k]["POSITION"].get<int>();
      CHECK(j["accessors"][pa].contains("min"));
      CHECK(j["accessors"][pa].contains("max"));
      const std::vector<double> dp = morph_accessor_values(doc, pa);
      REQUIRE(dp.size() == size_t(3 * count));
      for (int v = 0; v < count; ++v)
        for (int c = 0; c < 3; ++c) CHECK(dp[3 * v + c] == t.position_deltas(v, c));
      CHECK(prim["targets"][k].contains("NORMAL") == (t.normal_deltas.rows() > 0));
      if (t.normal_deltas.rows() > 0) {
        const std::vector<double> dn = morph_accessor_values(doc, prim["targets"][k]["NORMAL"].get<int>());
        for (int v = 0; v < count; ++v)
          for (int c = 0; c < 3; ++c) CHECK(dn[3 * v + c] == t.normal_deltas(v, c));
      }
    }
  }
  // Animations: "talk" has its rotation channel and two weights channels, "blink" (weights only) one.
  REQUIRE(j["animations"].size() == 2);
  for (size_t c = 0; c < rig.clips.size(); ++c) {
    const Clip& clip = rig.clips[c];
    const nlohmann::json& anim = j["animations"][c];
    CHECK(anim["name"] == clip.name);
    std::vector<nlohmann::json> weight_channels;
    for (const nlohmann::json& ch : anim["channels"])
      if (ch["target"]["path"] == "weights") weight_channels.push_back(ch);
    REQUIRE(weight_channels.size() == clip.weight_tracks.size());
    for (size_t t = 0; t < clip.weight_tracks.size(); ++t) {
      const WeightTrack& track = clip.weight_tracks[t];
      CHECK(weight_channels[t]["target"]["node"] == 3 + track.group);
      const nlohmann::json& sampler = anim["samplers"][weight_channels[t]["sampler"].get<int>()];
      const char* interp = track.interpolation == Interpolation::kCubicSpline ? "CUBICSPLINE"
                           : track.interpolation == Interpolation::kStep     ? "STEP"
                                                                             : "LINEAR";
      CHECK(sampler["interpolation"] == interp);
      const std::vector<double> times = morph_accessor_values(doc, sampler["input"].get<int>());
      const std::vector<double> values = morph_accessor_values(doc, sampler["output"].get<int>());
      REQUIRE(times.size() == track.times.size());
      for (size_t k = 0; k < times.size(); ++k) CHECK(times[k] == Approx(track.times[k]).margin(1e-7));
      REQUIRE(values.size() == track.values.size());
      for (size_t k = 0; k < values.size(); ++k) CHECK(values[k] == track.values[k]);
    }
  }
}

TEST_CASE("a generated morph rig exports validator-clean", "[io][export][morph][validator]") {
  const auto dir = test::scratch_dir("gltf_export_morph_validator");
  for (const char* name : {"face.glb", "face.gltf"}) {
    INFO(name);
    REQUIRE(io::export_gltf(test::make_morph_rig(), (dir / name).string()).ok());
    test::check_gltf_validator_clean(dir / name);
  }
}

TEST_CASE("Blender imports a generated morph rig's groups as shape keys and its weight tracks as their animation",
          "[io][export][morph][blender]") {
  if (!test::have_blender()) TANGIBLE_SKIP("blender is not installed (platform-notes.md: blender + python3-numpy)");
  const auto dir = test::scratch_dir("gltf_export_morph_blender");
  REQUIRE(io::export_gltf(test::make_morph_rig(), (dir / "face.glb").string()).ok());
  // Blender may suffix object names (Head.001): objects are found by prefix. Each action's shape-key curves:
  // "talk" animates the head's three keys at 4 keys and the tail's two at 3, "blink" the head's at 3.
  const std::string script = R"(
path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.import_scene.gltf(filepath=path)
def keys_of(prefix):
    for o in bpy.data.objects:
        if o.type == 'MESH' and o.name.startswith(prefix) and o.data.shape_keys:
            return [k.name for k in o.data.shape_keys.key_blocks]
    sys.exit("no mesh object " + prefix + " with shape keys")
if keys_of("Head") != ["Basis", "Smile", "Frown", "MouthOpen"]: sys.exit("Head keys: %s" % keys_of("Head"))
if keys_of("Tail") != ["Basis", "Curl", "Wag"]: sys.exit("Tail keys: %s" % keys_of("Tail"))
def curves(action_prefix):
    for a in bpy.data.actions:
        if a.name.startswith(action_prefix):
            return sorted((f.data_path, len(f.keyframe_points)) for f in a.fcurves if "key_blocks" in f.data_path)
    sys.exit("no action " + action_prefix)
want = {"talk_Head": [('key_blocks["Frown"].value', 4), ('key_blocks["MouthOpen"].value', 4), ('key_blocks["Smile"].value', 4)],
        "talk_Tail": [('key_blocks["Curl"].value', 3), ('key_blocks["Wag"].value', 3)],
        "blink_Head": [('key_blocks["Frown"].value', 3), ('key_blocks["MouthOpen"].value', 3), ('key_blocks["Smile"].value', 3)]}
for name, expected in want.items():
    if curves(name) != expected: sys.exit("%s: %s" % (name, curves(name)))
print("shape keys and their animation as written")
)";
  const test::BlenderRun run = test::run_blender_script(dir, script, "'" + (dir / "face.glb").string() + "'");
  INFO(run.output);
  CHECK(run.status == 0);
  CHECK(run.output.find("shape keys and their animation as written") != std::string::npos);
}
