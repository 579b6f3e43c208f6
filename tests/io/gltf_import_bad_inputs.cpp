// Every file of ../shared/corpus/bad-inputs: a clear error naming the file and the problem, or (valid but
// odd files) a correctly loaded rig.
#include <string>

#include "gltf_reference.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

struct BadInput {
  const char* path;        // under corpus/bad-inputs
  const char* file;        // the name the message must start with
  const char* expect;      // a phrase the message must contain
};

const BadInput kBadInputs[] = {
    {"AnimatedMorphCube_noskin/AnimatedMorphCube.glb", "AnimatedMorphCube.glb", "has no skin"},
    {"CesiumMan_Draco/CesiumMan.gltf", "CesiumMan.gltf", "requires extension KHR_draco_mesh_compression"},
    {"QuaterniusDragon_meshopt/Dragon.glb", "Dragon.glb", "requires extension EXT_meshopt_compression"},
    {"RiggedFigure_glTF1/RiggedFigure.glb", "RiggedFigure.glb", "glTF 1.0) is not supported"},
    {"assimp_IndexOutOfRange/AllIndicesOutOfRange.gltf", "AllIndicesOutOfRange.gltf", "index 65535 at element 0 is out of range"},
    {"assimp_IndexOutOfRange/IndexOutOfRange.gltf", "IndexOutOfRange.gltf", "index 255 at element 0 is out of range"},
    {"assimp_MissingBin/BoxTextured.gltf", "BoxTextured.gltf", "cannot read \"BoxTextured0.bin\""},
    {"assimp_wrongTypes/badArray.gltf", "badArray.gltf", "meshes/0/primitives: expected a non-empty array, got object"},
    {"assimp_wrongTypes/badExtension.gltf", "badExtension.gltf", "KHR_texture_transform: expected an object, got string"},
    {"assimp_wrongTypes/badNumber.gltf", "badNumber.gltf", "materials/0/normalTexture: required property \"index\" is missing"},
    {"assimp_wrongTypes/badObject.gltf", "badObject.gltf", "materials/0/pbrMetallicRoughness: expected an object, got array"},
    {"assimp_wrongTypes/badString.gltf", "badString.gltf", "scenes/0/name: expected a string, got number 42"},
    {"assimp_wrongTypes/badUint.gltf", "badUint.gltf", "expected an index into textures, got number -1"},
};

}  // namespace

TEST_CASE("import_gltf: each bad input gives one clear line naming the file and the problem", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const BadInput& bad : kBadInputs) {
    const std::string path = (test::corpus_dir() / "bad-inputs" / bad.path).string();
    INFO(path);
    REQUIRE(std::filesystem::exists(path));
    auto rig = io::import_gltf(path);
    REQUIRE_FALSE(rig.ok());
    INFO("message: " << rig.error());
    CHECK(rig.error().rfind(std::string(bad.file) + ": ", 0) == 0);
    CHECK(rig.error().find(bad.expect) != std::string::npos);
    CHECK(rig.error().find('\n') == std::string::npos);
  }
}

TEST_CASE("import_gltf: every file in bad-inputs is covered by a test", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::corpus_dir() / "bad-inputs")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    ++files;
    const std::string rel = std::filesystem::relative(entry.path(), test::corpus_dir() / "bad-inputs").string();
    bool listed = rel == "assimp_simple_skin/simple_skin.gltf";
    for (const BadInput& bad : kBadInputs) listed = listed || rel == bad.path;
    INFO(rel);
    CHECK(listed);
  }
  CHECK(files == 14);
}

TEST_CASE("import_gltf: simple_skin (mesh node is the parent of its joints) loads like gltfref", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  const std::string path = (test::corpus_dir() / "bad-inputs/assimp_simple_skin/simple_skin.gltf").string();
  auto rig = io::import_gltf(path);
  REQUIRE(rig.ok());
  const nlohmann::json info = test::run_gltfref({"info", path});
  CHECK(rig->skeleton.joint_count() == info["joints"].get<int>());
  int deforming = 0;
  for (uint8_t d : rig->skeleton.deforming) deforming += d;
  CHECK(deforming == info["deforming"].get<int>());
  CHECK(rig->mesh.triangle_count() == info["triangles_meshes"].get<int>());
  REQUIRE(rig->clips.size() == 1);
  CHECK(rig->clips[0].key_times.size() == info["clips"][0]["keyframes"].get<size_t>());
  CHECK(rig->report.computed_normals == rig->mesh.vertex_count());  // the file has no normals
  CHECK(rig->report.bind_vs_default_joints >= 1);  // its IBMs put the root 0.5 off its node translation
}
