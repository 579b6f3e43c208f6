// import_gltf_clips (io/gltf_clips.h) directly: animations to joint tracks.
#include "io/gltf_clips.h"

#include <catch2/catch.hpp>

#include "gltf_stage_support.h"
#include "io/gltf_skeleton.h"

using namespace tangible;

TEST_CASE("import_gltf_clips notes channels on non-joint nodes and keeps the rest", "[gltf_clips]") {
  test::TestGltf g = test::make_test_gltf();
  g.doc["animations"][0]["channels"][0]["target"]["node"] = 0;  // the mesh node: not a joint
  const io::GltfDocument doc = test::load_stage_document(g);
  Rig rig;
  io::GltfRigFrames frames;
  REQUIRE(io::import_gltf_skeleton(doc, rig, frames).ok());
  REQUIRE(io::import_gltf_clips(doc, frames, rig).ok());
  REQUIRE(rig.clips.size() == 1);
  CHECK(rig.clips[0].tracks.size() == 1);
  CHECK_FALSE(rig.report.notes.empty());
}

TEST_CASE("import_gltf_clips turns channels into tracks with their keys", "[gltf_clips]") {
  const io::GltfDocument doc = test::load_stage_document(test::make_test_gltf());
  Rig rig;
  io::GltfRigFrames frames;
  REQUIRE(io::import_gltf_skeleton(doc, rig, frames).ok());
  REQUIRE(io::import_gltf_clips(doc, frames, rig).ok());
  REQUIRE(rig.clips.size() == 1);
  const Clip& c = rig.clips[0];
  CHECK(c.name == "bend");
  CHECK(c.key_times == std::vector<double>{0.0, 1.0});
  CHECK(c.duration == 1.0);
  REQUIRE(c.tracks.size() == 2);
  for (const Track& t : c.tracks) {
    if (t.path == TrackPath::kRotation) {
      CHECK(t.joint == 1);  // knee
      CHECK(t.interpolation == Interpolation::kLinear);
      CHECK(std::abs(t.values[1].w() - 0.70710678) < 1e-6);
    } else {
      CHECK(t.path == TrackPath::kTranslation);
      CHECK(t.joint == 0);  // hip
      CHECK(t.interpolation == Interpolation::kStep);
      CHECK(t.values[1].y() == 0.5);
    }
  }
}
