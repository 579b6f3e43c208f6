// import_gltf_skeleton (io/gltf_skeleton.h) directly: joints, parents, frames for the later stages.
#include "io/gltf_skeleton.h"

#include <catch2/catch.hpp>

#include "gltf_stage_support.h"

using namespace tangible;
using Catch::Matchers::Contains;

TEST_CASE("import_gltf_skeleton refuses a singular inverse bind matrix", "[gltf_skeleton]") {
  test::TestGltf g = test::make_test_gltf();
  for (int k = 0; k < 16; ++k) test::set_stage_float(g, 4, 16 + k, 0.0f);
  const io::GltfDocument doc = test::load_stage_document(g);
  Rig rig;
  io::GltfRigFrames frames;
  Status st = io::import_gltf_skeleton(doc, rig, frames);
  REQUIRE_FALSE(st.ok());
  CHECK_THAT(st.error(), Contains("singular"));
}

TEST_CASE("import_gltf_skeleton builds joints parents-first and the frames", "[gltf_skeleton]") {
  const io::GltfDocument doc = test::load_stage_document(test::make_test_gltf());
  Rig rig;
  io::GltfRigFrames frames;
  REQUIRE(io::import_gltf_skeleton(doc, rig, frames).ok());
  const Skeleton& s = rig.skeleton;
  REQUIRE(s.joint_count() == 3);
  CHECK(s.names == std::vector<std::string>{"hip", "knee", "target"});
  CHECK(s.parents == std::vector<int>{-1, 0, 0});
  CHECK(s.gltf_nodes == std::vector<int>{1, 2, 3});
  CHECK(frames.node_joint == std::vector<int>{-1, 0, 1, 2});
  CHECK(frames.skin_space.size() == 1);
  CHECK((frames.bind_world[2].block<3, 1>(0, 3) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  CHECK(std::abs(frames.bind_diagonal - std::sqrt(2.0)) < 1e-12);  // joints at (0,0,0), (0,1,0), (0,0,1)
  CHECK(s.deforming == std::vector<uint8_t>{0, 0, 0});             // the mesh stage marks them
}

TEST_CASE(
    "import_gltf_skeleton: inverse bind matrices in the scene frame under a turned and scaled armature node",
    "[gltf_skeleton]") {
  // As Mixamo characters exported through Blender: the skinned mesh node and the root joint under an
  // "Armature" node turned 90 degrees about x and scaled by 0.01, the root joint undoing it, the vertices and
  // the inverse bind matrices in the scene frame. glTF ignores the skinned mesh node's transform, so the
  // bind pose is the default pose, not the default pose turned and shrunk by the armature.
  const double s = std::sqrt(0.5);
  for (bool scene_frame : {false, true}) {
    INFO((scene_frame ? "IBMs in the scene frame" : "IBMs in the mesh node's frame"));
    test::TestGltf g = test::make_test_gltf();
    g.doc["nodes"].push_back({{"name", "Armature"},
                              {"rotation", {s, 0.0, 0.0, s}},
                              {"scale", {0.01, 0.01, 0.01}},
                              {"children", {0, 1}}});
    g.doc["scenes"][0]["nodes"] = {4};
    if (scene_frame) {
      g.doc["nodes"][1]["rotation"] = {-s, 0.0, 0.0, s};
      g.doc["nodes"][1]["scale"] = {100.0, 100.0, 100.0};
    }
    const io::GltfDocument doc = test::load_stage_document(g);
    Rig rig;
    io::GltfRigFrames frames;
    REQUIRE(io::import_gltf_skeleton(doc, rig, frames).ok());
    // The knee's default world position: (0, 1, 0) in the scene frame, or the armature's image of it.
    const Eigen::Vector3d knee_default = frames.default_world[2].block<3, 1>(0, 3);
    CHECK((frames.bind_world[2].block<3, 1>(0, 3) - knee_default).norm() < 1e-9);
    CHECK((knee_default - (scene_frame ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(0, 0, 0.01))).norm() <
          1e-9);
    CHECK(frames.skin_space[0].isIdentity(1e-12) == scene_frame);
    CHECK(rig.report.bind_vs_default_joints == 0);
  }
}
