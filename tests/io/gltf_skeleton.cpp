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
