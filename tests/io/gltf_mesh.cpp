// import_gltf_meshes and its primitive stages (io/gltf_mesh.h, io/gltf_primitive.h) directly.
#include "io/gltf_mesh.h"

#include <catch2/catch.hpp>

#include "gltf_stage_support.h"
#include "io/gltf_primitive.h"

using namespace tangible;
using Catch::Matchers::Contains;

namespace {
struct MeshStage {
  io::GltfDocument doc;
  Rig rig;
  io::GltfRigFrames frames;
};
MeshStage mesh_stage(const test::TestGltf& g) {
  MeshStage s{test::load_stage_document(g), {}, {}};
  REQUIRE(io::import_gltf_skeleton(s.doc, s.rig, s.frames).ok());
  return s;
}
}  // namespace

TEST_CASE("triangulate_elements: lists, strips and fans, other modes give none", "[gltf_mesh]") {
  const std::vector<uint32_t> e = {0, 1, 2, 3, 4};
  CHECK(io::triangulate_elements(e, TINYGLTF_MODE_POINTS).empty());
  CHECK(io::triangulate_elements({0, 1}, TINYGLTF_MODE_TRIANGLE_STRIP).empty());
  CHECK(io::triangulate_elements(e, TINYGLTF_MODE_TRIANGLES) == std::vector<uint32_t>{0, 1, 2});
  // glTF 2.0, 3.7.2.1: strip triangle i is {v_i, v_(i+1+i%2), v_(i+2-i%2)}, fan triangle i {v_(i+1), v_(i+2), v_0}.
  CHECK(io::triangulate_elements(e, TINYGLTF_MODE_TRIANGLE_STRIP) ==
        std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4});
  CHECK(io::triangulate_elements(e, TINYGLTF_MODE_TRIANGLE_FAN) ==
        std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0});
}

TEST_CASE("import_gltf_meshes refuses a primitive without POSITION or with mismatched counts",
          "[gltf_mesh]") {
  test::TestGltf g = test::make_test_gltf();
  g.doc["meshes"][0]["primitives"][0]["attributes"].erase("POSITION");
  g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 0;
  MeshStage s = mesh_stage(g);
  Status st = io::import_gltf_meshes(s.doc, s.frames, {}, s.rig);
  REQUIRE_FALSE(st.ok());
  CHECK_THAT(st.error(), Contains("stage.gltf: meshes/0/primitives/0: has no POSITION attribute"));
  g = test::make_test_gltf();
  g.doc["accessors"][2]["count"] = 3;
  MeshStage c = mesh_stage(g);
  st = io::import_gltf_meshes(c.doc, c.frames, {}, c.rig);
  REQUIRE_FALSE(st.ok());
  CHECK_THAT(st.error(), Contains("WEIGHTS_0): has 3 elements but POSITION has 4"));
}

TEST_CASE("import_gltf_meshes places, weights and triangulates the quad", "[gltf_mesh]") {
  MeshStage s = mesh_stage(test::make_test_gltf());
  REQUIRE(io::import_gltf_meshes(s.doc, s.frames, {}, s.rig).ok());
  const SkinnedMesh& m = s.rig.mesh;
  REQUIRE(m.vertex_count() == 4);
  CHECK(m.triangle_count() == 2);
  CHECK(m.indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
  CHECK(m.weights(3, 0) == 1.0f);  // 0.5 renormalised
  CHECK(m.joints(3, 0) == 1);
  CHECK(s.rig.report.renormalised_weights == 1);
  CHECK(s.rig.report.computed_normals == 4);  // no NORMAL: from the triangles, +z
  CHECK(std::abs(m.normals(0, 2) - 1.0f) < 1e-6f);
  CHECK(s.rig.skeleton.deforming == std::vector<uint8_t>{1, 1, 0});
  REQUIRE(m.parts.size() == 1);
  CHECK(m.parts[0].name == "quad");

  io::ImportOptions no_mesh;
  no_mesh.load_mesh = false;
  MeshStage light = mesh_stage(test::make_test_gltf());
  REQUIRE(io::import_gltf_meshes(light.doc, light.frames, no_mesh, light.rig).ok());
  CHECK(light.rig.mesh.vertex_count() == 0);
  CHECK(light.rig.skeleton.deforming == std::vector<uint8_t>{1, 1, 0});
}
