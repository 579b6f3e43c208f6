// Compressed glTF (io/gltf_compression.h, io/draco_decode.h, io/meshopt_decode.h): the decoders refuse
// what their formats forbid; the corpus' Draco and meshopt files open like their sources; corrupt streams
// give one clear line naming the mesh and primitive, never a crash.
#include <algorithm>
#include <string>
#include <vector>

#include "gltf_compression_support.h"
#include "io/draco_decode.h"
#include "io/gltf_import.h"
#include "io/meshopt_decode.h"
#include "test_support.h"

using namespace tangible;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

std::filesystem::path bad_inputs() { return test::corpus_dir() / "bad-inputs"; }

void check_one_line(const Result<Rig>& rig, const std::string& file, const std::string& phrase) {
  REQUIRE_FALSE(rig.ok());
  INFO("message: " << rig.error());
  CHECK_THAT(rig.error(), StartsWith(file + ": "));
  CHECK_THAT(rig.error(), Contains(phrase));
  CHECK(rig.error().find('\n') == std::string::npos);
}

Eigen::Vector3f box_size(const Rig& rig) {
  return rig.mesh.positions.colwise().maxCoeff() - rig.mesh.positions.colwise().minCoeff();
}

}  // namespace

TEST_CASE("check_meshopt_layout refuses what EXT_meshopt_compression forbids", "[gltf_compression]") {
  using io::MeshoptFilter;
  using io::MeshoptMode;
  auto error = [](MeshoptMode mode, MeshoptFilter filter, size_t count, size_t stride) {
    Status st = io::check_meshopt_layout({mode, filter, count, stride});
    return st.ok() ? std::string("ok") : st.error();
  };
  CHECK_THAT(error(MeshoptMode::kAttributes, MeshoptFilter::kNone, 3, 0), Contains("outside 1..256"));
  CHECK_THAT(error(MeshoptMode::kAttributes, MeshoptFilter::kNone, 3, 260), Contains("outside 1..256"));
  CHECK_THAT(error(MeshoptMode::kAttributes, MeshoptFilter::kNone, 3, 6), Contains("not a multiple of 4"));
  CHECK_THAT(error(MeshoptMode::kAttributes, MeshoptFilter::kOctahedral, 3, 12),
             Contains("4 or 8 for filter OCTAHEDRAL"));
  CHECK_THAT(error(MeshoptMode::kAttributes, MeshoptFilter::kQuaternion, 3, 4),
             Contains("8 for filter QUATERNION"));
  CHECK_THAT(error(MeshoptMode::kTriangles, MeshoptFilter::kNone, 4, 2), Contains("not a multiple of 3"));
  CHECK_THAT(error(MeshoptMode::kIndices, MeshoptFilter::kNone, 4, 3), Contains("2 or 4 for index data"));
  CHECK_THAT(error(MeshoptMode::kTriangles, MeshoptFilter::kExponential, 3, 4),
             Contains("only allowed with mode ATTRIBUTES"));
  CHECK(error(MeshoptMode::kAttributes, MeshoptFilter::kExponential, 3, 12) == "ok");
  CHECK(error(MeshoptMode::kIndices, MeshoptFilter::kNone, 5, 4) == "ok");
}

TEST_CASE("the decoders refuse streams that are not theirs", "[gltf_compression]") {
  const std::vector<unsigned char> junk = {'n', 'o', 't', ' ', 'a', ' ', 's', 't', 'r', 'e', 'a', 'm'};
  for (io::MeshoptMode mode :
       {io::MeshoptMode::kAttributes, io::MeshoptMode::kTriangles, io::MeshoptMode::kIndices}) {
    auto d = io::decode_meshopt_view(junk.data(), junk.size(), {mode, io::MeshoptFilter::kNone, 3, 4});
    REQUIRE_FALSE(d.ok());
    CHECK_THAT(d.error(), Contains("corrupt or truncated"));
  }
  auto empty = io::decode_draco_mesh(junk.data(), 0, {});
  REQUIRE_FALSE(empty.ok());
  CHECK_THAT(empty.error(), StartsWith("Draco: "));
  auto wrong = io::decode_draco_mesh(junk.data(), junk.size(), {});
  REQUIRE_FALSE(wrong.ok());
  CHECK_THAT(wrong.error(), StartsWith("Draco: "));
}

TEST_CASE("corrupt Draco streams give one clear line naming the mesh and primitive",
          "[gltf_compression][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const test::GlbParts good = test::cesium_draco_parts(bad_inputs() / "CesiumMan_Draco");
  const nlohmann::json& view = good.doc["bufferViews"][4];  // the Draco stream of meshes/0/primitives/0
  const size_t at = view.value("byteOffset", size_t(0)), length = view["byteLength"].get<size_t>();
  const std::string where = "meshes/0/primitives/0 (KHR_draco_mesh_compression): ";
  SECTION("truncated") {
    test::GlbParts p = good;
    p.doc["bufferViews"][4]["byteLength"] = length / 2;
    check_one_line(io::import_gltf_from_memory(test::join_glb_parts(p), "CesiumMan.glb"), "CesiumMan.glb",
                   where + "Draco: ");
  }
  SECTION("magic bytes flipped") {
    test::GlbParts p = good;
    p.bin[at] ^= 0x01;
    check_one_line(io::import_gltf_from_memory(test::join_glb_parts(p), "CesiumMan.glb"), "CesiumMan.glb",
                   where + "Draco: ");
  }
  SECTION("an attribute id the stream does not have") {
    test::GlbParts p = good;
    p.doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]
         ["POSITION"] = 42;
    check_one_line(io::import_gltf_from_memory(test::join_glb_parts(p), "CesiumMan.glb"), "CesiumMan.glb",
                   where + "attribute 42 is missing from the Draco stream");
  }
  SECTION("bit flips anywhere in the stream: a clear line or a valid rig, never a crash") {
    for (size_t k = 1; k <= 24; ++k) {
      test::GlbParts p = good;
      p.bin[at + k * (length - 1) / 25] ^= static_cast<unsigned char>(1u << (k % 8));
      auto rig = io::import_gltf_from_memory(test::join_glb_parts(p), "CesiumMan.glb");
      INFO("flip " << k << ": " << (rig.ok() ? std::string("loaded") : rig.error()));
      if (!rig.ok()) CHECK(rig.error().find('\n') == std::string::npos);
      if (!rig.ok()) CHECK_THAT(rig.error(), StartsWith("CesiumMan.glb: "));
    }
  }
}

TEST_CASE("corrupt meshopt streams give one clear line naming the mesh and primitive",
          "[gltf_compression][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const test::GlbParts good =
      test::split_glb_parts(test::read_file_bytes(bad_inputs() / "QuaterniusDragon_meshopt/Dragon.glb"));
  // bufferViews/1: the positions of meshes/0 (ATTRIBUTES); bufferViews/2: its triangles (TRIANGLES).
  const nlohmann::json& positions = good.doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"];
  const nlohmann::json& triangles = good.doc["bufferViews"][2]["extensions"]["EXT_meshopt_compression"];
  REQUIRE(positions["mode"] == "ATTRIBUTES");
  REQUIRE(triangles["mode"] == "TRIANGLES");
  SECTION("truncated vertex stream") {
    test::GlbParts p = good;
    p.doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["byteLength"] =
        positions["byteLength"].get<int>() / 2;
    check_one_line(
        io::import_gltf_from_memory(test::join_glb_parts(p), "Dragon.glb"), "Dragon.glb",
        "meshes/0/primitives/0/attributes/POSITION: bufferViews/1 (EXT_meshopt_compression): the meshopt "
        "stream is corrupt or truncated");
  }
  SECTION("truncated index stream") {
    test::GlbParts p = good;
    p.doc["bufferViews"][2]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 16;
    check_one_line(
        io::import_gltf_from_memory(test::join_glb_parts(p), "Dragon.glb"), "Dragon.glb",
        "meshes/0/primitives/0/indices: bufferViews/2 (EXT_meshopt_compression): the meshopt stream is "
        "corrupt or truncated");
  }
  SECTION("header byte flipped") {
    test::GlbParts p = good;
    p.bin[positions.value("byteOffset", size_t(0))] ^= 0x40;
    check_one_line(io::import_gltf_from_memory(test::join_glb_parts(p), "Dragon.glb"), "Dragon.glb",
                   "bufferViews/1 (EXT_meshopt_compression): the meshopt stream is corrupt or truncated");
  }
  SECTION("compressed range past the end of its buffer") {
    test::GlbParts p = good;
    p.doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["byteOffset"] = good.bin.size();
    check_one_line(io::import_gltf_from_memory(test::join_glb_parts(p), "Dragon.glb"), "Dragon.glb",
                   "past the end of buffers/0");
  }
  SECTION("a schema error in the extension") {
    test::GlbParts p = good;
    p.doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["mode"] = "POINTS";
    check_one_line(io::import_gltf_from_memory(test::join_glb_parts(p), "Dragon.glb"), "Dragon.glb",
                   "bufferViews/1/extensions/EXT_meshopt_compression/mode: expected one of "
                   "ATTRIBUTES,TRIANGLES,INDICES");
  }
  SECTION("bit flips anywhere in the streams: a clear line or a valid rig, never a crash") {
    const size_t end = good.bin.size();
    for (size_t k = 1; k <= 24; ++k) {
      test::GlbParts p = good;
      p.bin[k * (end - 1) / 25] ^= static_cast<unsigned char>(1u << (k % 8));
      auto rig = io::import_gltf_from_memory(test::join_glb_parts(p), "Dragon.glb");
      INFO("flip " << k << ": " << (rig.ok() ? std::string("loaded") : rig.error()));
      if (!rig.ok()) CHECK(rig.error().find('\n') == std::string::npos);
      if (!rig.ok()) CHECK_THAT(rig.error(), StartsWith("Dragon.glb: "));
    }
  }
}

TEST_CASE("the corpus' Draco and meshopt files open like their sources", "[gltf_compression][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  auto draco = io::import_gltf((bad_inputs() / "CesiumMan_Draco/CesiumMan.gltf").string());
  INFO((draco.ok() ? std::string("opened") : draco.error()));
  REQUIRE(draco.ok());
  CHECK(draco->skeleton.joint_count() == 19);
  CHECK(draco->mesh.triangle_count() == 4672);
  // Its accessors keep the 3273 vertices of before compression (COLLADA2GLTF); the stream decodes to 3572
  // points, as `gltf-transform copy` (4.5.1) writes them: the decoded data is used, and the import says so.
  CHECK(draco->mesh.vertex_count() == 3572);
  CHECK(draco->clips.size() == 1);
  CHECK(std::any_of(draco->report.notes.begin(), draco->report.notes.end(), [](const std::string& n) {
    return n.find("compressed with KHR_draco_mesh_compression (1 primitive(s))") != std::string::npos;
  }));
  CHECK(std::any_of(draco->report.notes.begin(), draco->report.notes.end(), [](const std::string& n) {
    return n.find("meshes/0/primitives/0 (KHR_draco_mesh_compression): its accessors say 3273 vertices, the "
                  "Draco stream has 3572; the decoded data is used") != std::string::npos;
  }));

  auto meshopt = io::import_gltf((bad_inputs() / "QuaterniusDragon_meshopt/Dragon.glb").string());
  INFO((meshopt.ok() ? std::string("opened") : meshopt.error()));
  REQUIRE(meshopt.ok());
  auto plain = io::import_gltf((test::corpus_dir() / "QuaterniusDragon/Dragon.glb").string());
  REQUIRE(plain.ok());
  CHECK(meshopt->skeleton.joint_count() == plain->skeleton.joint_count());
  CHECK(meshopt->skeleton.deforming == plain->skeleton.deforming);
  CHECK(meshopt->mesh.triangle_count() == plain->mesh.triangle_count());
  CHECK(meshopt->clips.size() == plain->clips.size());
  // Quantized positions (KHR_mesh_quantization): the same box to a small fraction of its size.
  const double diag = box_size(*plain).norm();
  CHECK((box_size(*meshopt) - box_size(*plain)).norm() < 1e-3 * diag);
  CHECK(std::any_of(meshopt->report.notes.begin(), meshopt->report.notes.end(), [](const std::string& n) {
    return n.find("EXT_meshopt_compression") != std::string::npos;
  }));
}
