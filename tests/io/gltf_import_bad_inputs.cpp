// Every file of ../shared/corpus/bad-inputs: a clear error naming the file and the problem, or (valid but
// odd files, and the compressed ones kept there for history) a correctly loaded rig.
#include <algorithm>
#include <string>

#include "gltf_bad_inputs.h"
#include "gltf_reference.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

using test::kBadInputs;
using test::kOpeningInputs;

TEST_CASE("import_gltf: each bad input gives one clear line naming the file and the problem", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const test::BadInput& bad : kBadInputs) {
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

TEST_CASE("import_gltf: the valid files of bad-inputs open", "[corpus][gltf_import]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const test::OpeningInput& good : kOpeningInputs) {
    const std::string path = (test::corpus_dir() / "bad-inputs" / good.path).string();
    INFO(path);
    REQUIRE(std::filesystem::exists(path));
    auto rig = io::import_gltf(path);
    INFO((rig.ok() ? std::string("opened") : "message: " + rig.error()));
    REQUIRE(rig.ok());
    CHECK(rig->skeleton.joint_count() > 0);
    CHECK(rig->mesh.triangle_count() > 0);
    if (!good.note) continue;
    CHECK(std::any_of(rig->report.notes.begin(), rig->report.notes.end(),
                      [&](const std::string& n) { return n.find(good.note) != std::string::npos; }));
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
    bool listed = false;
    for (const test::BadInput& bad : kBadInputs) listed = listed || rel == bad.path;
    for (const test::OpeningInput& good : kOpeningInputs) listed = listed || rel == good.path;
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
