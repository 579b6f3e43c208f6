// import_gltf on small files built in the test: first broken ones (each must give a clear error naming the
// file and the element), then valid but odd ones.
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include "core/rig/clip_sampling.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/skinning.h"
#include "gltf_test_file.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;
using test::TestGltf;

namespace {

Result<Rig> load(const TestGltf& g) { return io::import_gltf_from_memory(g.gltf_bytes(), "test.gltf"); }

Result<Rig> load_bytes(const std::string& text) {
  return io::import_gltf_from_memory(std::vector<unsigned char>(text.begin(), text.end()), "test.gltf");
}

// The error of a load that must fail, with the file name first and no line break.
std::string error_of(const Result<Rig>& r) {
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().rfind("test.gltf: ", 0) == 0);
  CHECK(r.error().find('\n') == std::string::npos);
  return r.error();
}

void set_float(TestGltf& g, int accessor, size_t component, float value) {
  const size_t offset = g.doc["bufferViews"][g.doc["accessors"][accessor]["bufferView"].get<int>()]["byteOffset"].get<size_t>();
  std::memcpy(g.bin.data() + offset + component * 4, &value, 4);
}

}  // namespace

using Catch::Matchers::Contains;

TEST_CASE("import_gltf rejects what is not glTF 2.0", "[gltf_import]") {
  CHECK_THAT(error_of(load_bytes("")), Contains("the file is empty"));
  CHECK_THAT(error_of(load_bytes("hello")), Contains("neither GLB nor JSON"));
  CHECK_THAT(error_of(load_bytes("{\"asset\": ")), Contains("invalid JSON (parse error at line 1"));
  CHECK_THAT(error_of(load_bytes("[1, 2]")), Contains("top-level JSON value is not an object"));
  CHECK_THAT(error_of(load_bytes("{\"asset\": {\"version\": \"1.0\"}}")), Contains("glTF version \"1.0\" is not supported"));
  CHECK_THAT(error_of(load_bytes("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"translation\": [NaN, 0, 0]}]}")),
             Contains("invalid JSON"));
  CHECK_THAT(error_of(load_bytes("{\"nodes\": []}")), Contains("no \"asset\" object"));
  const TestGltf g = test::make_test_gltf();
  auto glb1 = g.glb_bytes(1);
  CHECK_THAT(error_of(io::import_gltf_from_memory(glb1, "test.gltf")), Contains("GLB container version 1 (glTF 1.0)"));
  auto glb = g.glb_bytes();
  glb.resize(glb.size() - 10);
  CHECK_THAT(error_of(io::import_gltf_from_memory(glb, "test.gltf")), Contains("truncated"));
  glb.resize(11);
  CHECK_THAT(error_of(io::import_gltf_from_memory(glb, "test.gltf")), Contains("too short for a GLB header"));
}

TEST_CASE("import_gltf rejects wrong JSON types and index ranges", "[gltf_import]") {
  TestGltf g = test::make_test_gltf();
  g.doc["nodes"][1]["name"] = 5;
  CHECK_THAT(error_of(load(g)), Contains("nodes/1/name: expected a string, got number 5"));
  g = test::make_test_gltf();
  g.doc["nodes"][1]["children"] = {2, 9};
  CHECK_THAT(error_of(load(g)), Contains("nodes/1/children/1: index 9 out of range (nodes has 4)"));
  g = test::make_test_gltf();
  g.doc["accessors"][0]["count"] = -1;
  CHECK_THAT(error_of(load(g)), Contains("accessors/0/count: expected a non-negative integer"));
  g = test::make_test_gltf();
  g.doc["skins"][0]["joints"] = "1 2 3";
  CHECK_THAT(error_of(load(g)), Contains("skins/0/joints: expected an array of indices"));
  g = test::make_test_gltf();
  g.doc["animations"][0]["channels"][0]["sampler"] = 2;
  CHECK_THAT(error_of(load(g)), Contains("animations/0/channels/0/sampler: index 2 out of range (samplers has 2)"));
  g = test::make_test_gltf();
  g.doc["nodes"][2]["children"] = {1};
  CHECK_THAT(error_of(load(g)), Contains("cycle"));
  g = test::make_test_gltf();
  g.doc["nodes"][0]["children"] = {2};
  CHECK_THAT(error_of(load(g)), Contains("nodes/2 has two parents"));
}

TEST_CASE("import_gltf rejects unsupported required extensions by name", "[gltf_import]") {
  TestGltf g = test::make_test_gltf();
  g.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};  // would place the mesh where we do not look
  CHECK_THAT(error_of(load(g)),
             Contains("requires extension EXT_mesh_gpu_instancing, which Tangible does not support"));
  g.doc["extensionsRequired"] = {"KHR_materials_unlit", "EXT_mesh_gpu_instancing"};  // the one it lacks
  CHECK_THAT(error_of(load(g)), Contains("requires extension EXT_mesh_gpu_instancing"));
  g.doc["extensionsRequired"] = {"KHR_materials_unlit"};  // changes nothing we read
  CHECK(load(g).ok());
  // Decoded (io/gltf_compression.h): required but unused here, they change nothing either.
  g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression"};
  CHECK(load(g).ok());
}

TEST_CASE("import_gltf rejects missing and short buffers", "[gltf_import]") {
  const auto dir = test::scratch_dir("gltf_missing_buffer");
  TestGltf g = test::make_test_gltf();
  nlohmann::json d = g.doc;
  d["buffers"] = {{{"byteLength", g.bin.size()}, {"uri", "missing.bin"}}};
  std::ofstream(dir / "test.gltf") << d.dump();
  auto r = io::import_gltf((dir / "test.gltf").string());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Contains("test.gltf: buffers/0: cannot read \"missing.bin\""));
  // Present but shorter than its byteLength.
  std::ofstream(dir / "missing.bin", std::ios::binary).write(reinterpret_cast<const char*>(g.bin.data()), 10);
  r = io::import_gltf((dir / "test.gltf").string());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Contains("has only 10 bytes"));
  // The full buffer beside the file: loads.
  std::ofstream(dir / "missing.bin", std::ios::binary).write(reinterpret_cast<const char*>(g.bin.data()), g.bin.size());
  CHECK(io::import_gltf((dir / "test.gltf").string()).ok());
  // From memory there is no folder to read it from.
  const std::string text = d.dump();
  CHECK_THAT(error_of(io::import_gltf_from_memory(std::vector<unsigned char>(text.begin(), text.end()), "test.gltf")),
             Contains("external file"));
  // The file itself missing.
  r = io::import_gltf((dir / "nothere.glb").string());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Contains("nothere.glb: cannot read file"));
}

TEST_CASE("import_gltf bounds-checks accessors", "[gltf_import]") {
  TestGltf g = test::make_test_gltf();
  g.doc["accessors"][0]["count"] = 5;  // 5 x 12 bytes > the 48-byte view
  CHECK_THAT(error_of(load(g)), Contains("accessors/0 (meshes/0/primitives/0/attributes/POSITION): count x stride exceeds bufferViews/0 (60 > 48 bytes)"));
  g = test::make_test_gltf();
  g.doc["bufferViews"][0]["byteLength"] = 100000;
  CHECK_THAT(error_of(load(g)), Contains("bufferViews/0: ends at byte 100000, past the end of buffers/0"));
  g = test::make_test_gltf();
  g.doc["bufferViews"][0]["byteStride"] = 8;  // smaller than a VEC3 float
  CHECK_THAT(error_of(load(g)), Contains("byteStride 8 of bufferViews/0 is smaller than the element size 12"));
  g = test::make_test_gltf();
  g.doc["accessors"][4]["count"] = 2;  // IBMs for 3 joints
  g.doc["accessors"][4]["count"] = 2;
  CHECK_THAT(error_of(load(g)), Contains("2 matrices for 3 joints"));
  g = test::make_test_gltf();
  g.doc["accessors"][0]["sparse"] = {{"count", 1},
                                    {"indices", {{"bufferView", 3}, {"componentType", 5123}}},
                                    {"values", {{"bufferView", 0}}}};
  g.doc["accessors"][0]["count"] = 4;
  // sparse index = indices[0] = 0: fine; make it out of range through a count of 1 on a 4-element accessor
  CHECK(load(g).ok());
  g.doc["accessors"][0]["count"] = 1;
  g.doc["accessors"][1]["count"] = 1;
  g.doc["accessors"][2]["count"] = 1;
  g.doc["accessors"][3]["count"] = 0;
  g.doc["accessors"][0]["sparse"]["indices"]["byteOffset"] = 4;  // index 2 >= count 1
  CHECK_THAT(error_of(load(g)), Contains("sparse/indices: index 2 is out of range (count 1)"));
}

TEST_CASE("import_gltf rejects indices and joint indices out of range", "[gltf_import]") {
  TestGltf g = test::make_test_gltf();
  const size_t off = g.doc["bufferViews"][3]["byteOffset"].get<size_t>();
  g.bin[off + 2 * 5] = 7;  // indices[5] = 7 with 4 vertices
  CHECK_THAT(error_of(load(g)), Contains("meshes/0/primitives/0/indices: index 7 at element 5 is out of range (the primitive has 4 vertices)"));
  g = test::make_test_gltf();
  const size_t joff = g.doc["bufferViews"][1]["byteOffset"].get<size_t>();
  g.bin[joff + 4 * 2] = 9;  // vertex 2's first joint, weight 1
  CHECK_THAT(error_of(load(g)), Contains("JOINTS_0): joint index 9 at vertex 2 is out of range for skins/0 (3 joints)"));
  g.bin[joff + 4 * 2] = 1;
  g.bin[joff + 4 * 2 + 3] = 200;  // a joint index under weight 0 is never used: accepted
  CHECK(load(g).ok());
}

TEST_CASE("import_gltf rejects NaN and infinity in accessors", "[gltf_import]") {
  TestGltf g = test::make_test_gltf();
  set_float(g, 0, 4, std::numeric_limits<float>::quiet_NaN());  // vertex 1, y
  CHECK_THAT(error_of(load(g)), Contains("accessors/0 (meshes/0/primitives/0/attributes/POSITION): element 1 is not a finite number (NaN)"));
  g = test::make_test_gltf();
  set_float(g, 4, 16 + 13, std::numeric_limits<float>::infinity());
  CHECK_THAT(error_of(load(g)), Contains("skins/0/inverseBindMatrices): element 1 is not a finite number (infinity)"));
  g = test::make_test_gltf();
  set_float(g, 2, 0, std::numeric_limits<float>::infinity());  // NaN weights are repaired (below), infinity not
  CHECK_THAT(error_of(load(g)), Contains("WEIGHTS_0): element 0 is not a finite number (infinity)"));
}

TEST_CASE("import_gltf repairs NaN weights and says how", "[gltf_import]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto notes = [](const Rig& rig) {  // one per line
    std::string all;
    for (const std::string& n : rig.report.notes) all += n + "\n";
    return all;
  };
  const auto plain = load(test::make_test_gltf());
  REQUIRE(plain.ok());
  // Vertex 0 (1 on hip): all NaN. It shares an edge with vertices 1 (hip, at distance 1), 2 and 3 (knee,
  // farther): it takes vertex 1's row.
  TestGltf g = test::make_test_gltf();
  for (size_t c = 0; c < 4; ++c) set_float(g, 2, c, nan);
  auto rig = load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(notes(*rig), Contains("1 vertices have no usable weight (all NaN or zero); repaired: 1 from their "
                                   "nearest weighted neighbour by mesh edges, 0 from the nearest weighted vertex "
                                   "by distance, 0 bound rigidly"));
  CHECK(rig->mesh.joints.row(0) == plain->mesh.joints.row(1));
  CHECK(rig->mesh.weights.row(0) == plain->mesh.weights.row(1));
  // Vertex 2 (1 on knee) with a NaN beside its weight: renormalised over the finite entries, unchanged.
  g = test::make_test_gltf();
  set_float(g, 2, 2 * 4 + 1, nan);
  rig = load(g);
  REQUIRE(rig.ok());
  CHECK_THAT(notes(*rig), Contains("1 vertices have some NaN weights; renormalised over their finite weights"));
  CHECK(rig->mesh.weights.row(2) == plain->mesh.weights.row(2));
  CHECK(rig->mesh.joints.row(2) == plain->mesh.joints.row(2));
  // Nothing to repair from: NaN positions stay an error (above), as do NaN inverse bind matrices.
  g = test::make_test_gltf();
  set_float(g, 4, 16 + 13, nan);
  CHECK_THAT(error_of(load(g)), Contains("skins/0/inverseBindMatrices): element 1 is not a finite number (NaN)"));
}

TEST_CASE("import_gltf rejects broken skins and animations", "[gltf_import]") {
  // Neither a skin nor morph targets (a morph-only file opens in morph mode: tests/io/gltf_morph_targets.cpp).
  TestGltf g = test::make_test_gltf();
  g.doc.erase("skins");
  g.doc["nodes"][0].erase("skin");
  CHECK_THAT(error_of(load(g)), Contains("has no skin: there is no skeleton to animate and no morph target to drive"));
  g = test::make_test_gltf();
  for (int k = 0; k < 16; ++k) set_float(g, 4, 16 + k, 0.0f);
  CHECK_THAT(error_of(load(g)), Contains("the matrix of joint node 2 is singular"));
  g = test::make_test_gltf();
  set_float(g, 5, 1, 0.0f);  // times 0, 0
  CHECK_THAT(error_of(load(g)), Contains("key times are not strictly increasing at key 0"));
  g = test::make_test_gltf();
  g.doc["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE";  // needs 3 values per key
  CHECK_THAT(error_of(load(g)), Contains("has 2 values, expected 6 for 2 keys"));
  g = test::make_test_gltf();
  g.doc["animations"][0]["channels"][0]["target"]["path"] = "translation";  // VEC4 output
  CHECK_THAT(error_of(load(g)), Contains("must be VEC3, not VEC4"));
  g = test::make_test_gltf();
  g.doc["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0");
  CHECK_THAT(error_of(load(g)), Contains("has JOINTS_0 without WEIGHTS_0"));
}

TEST_CASE("import_gltf loads the small rig, as .gltf and as .glb", "[gltf_import]") {
  const TestGltf g = test::make_test_gltf();
  for (const auto& bytes : {g.gltf_bytes(), g.glb_bytes()}) {
    auto rig = io::import_gltf_from_memory(bytes, "test.gltf");
    REQUIRE(rig.ok());
    const Skeleton& s = rig->skeleton;
    REQUIRE(s.joint_count() == 3);
    CHECK(s.names == std::vector<std::string>{"hip", "knee", "target"});
    CHECK(s.parents == std::vector<int>{-1, 0, 0});
    CHECK(s.deforming == std::vector<uint8_t>{1, 1, 0});  // "target" is a control bone
    CHECK(rig->mesh.vertex_count() == 4);
    CHECK(rig->mesh.triangle_count() == 2);
    CHECK(rig->report.renormalised_weights == 1);  // vertex 3 summed to 0.5
    CHECK(rig->mesh.weights(3, 0) == 1.0f);
    CHECK(rig->report.computed_normals == 4);
    for (int v = 0; v < 4; ++v) CHECK(std::abs(std::abs(rig->mesh.normals(v, 2)) - 1.0f) < 1e-6f);
    REQUIRE(rig->clips.size() == 1);
    CHECK(rig->clips[0].name == "bend");
    CHECK(rig->clips[0].key_times == std::vector<double>{0.0, 1.0});
    CHECK(rig->clips[0].duration == 1.0);
    CHECK(rig->samples.size() == 2);
    CHECK(rig->report.bind_vs_default_joints == 0);
    // At t = 1 the knee is turned 90 degrees about z and the hip (STEP) has moved up 0.5.
    Matrix4dVector world;
    forward_kinematics(s, sample_clip(s, rig->clips[0], 1.0), world);
    CHECK((world[0].block<3, 1>(0, 3) - Eigen::Vector3d(0, 0.5, 0)).norm() < 1e-6);
    CHECK((world[1].block<3, 1>(0, 3) - Eigen::Vector3d(0, 1.5, 0)).norm() < 1e-6);
    CHECK((world[2].block<3, 1>(0, 3) - Eigen::Vector3d(0, 0.5, 1)).norm() < 1e-6);
  }
}

TEST_CASE("import_gltf handles valid but odd files", "[gltf_import]") {
  SECTION("unnamed clips get stable names, duplicate names are made unique") {
    TestGltf g = test::make_test_gltf();
    g.doc["animations"][0].erase("name");
    g.doc["animations"].push_back(g.doc["animations"][0]);
    g.doc["animations"][1]["name"] = "clip0";
    auto rig = load(g);
    REQUIRE(rig.ok());
    CHECK(rig->clips[0].name == "clip0");
    CHECK(rig->clips[1].name == "clip0_1");
  }
  SECTION("materials give base colours; missing or broken images are not needed") {
    const auto dir = test::scratch_dir("gltf_missing_image");
    TestGltf g = test::make_test_gltf();
    g.doc["images"] = {{{"uri", "nothere.png"}}, {{"uri", "data:image/png;base64,AAAA"}}};
    g.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
    nlohmann::json pbr;
    pbr["baseColorFactor"] = {0.5, 0.25, 1.0, 1.0};
    pbr["baseColorTexture"] = {{"index", 0}};
    g.doc["materials"] = {{{"name", "fur"}, {"pbrMetallicRoughness", pbr}}};
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const auto bytes = g.gltf_bytes();
    std::ofstream(dir / "test.gltf", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    auto rig = io::import_gltf((dir / "test.gltf").string());
    REQUIRE(rig.ok());
    REQUIRE(rig->mesh.parts.size() == 1);
    CHECK(rig->mesh.parts[0].name == "quad / fur");
    CHECK(rig->mesh.parts[0].base_color == Eigen::Vector4f(0.5f, 0.25f, 1.0f, 1.0f));
  }
  SECTION("non-indexed triangle strips and fans") {
    for (int mode : {5, 6}) {
      TestGltf g = test::make_test_gltf();
      g.doc["meshes"][0]["primitives"][0].erase("indices");
      g.doc["meshes"][0]["primitives"][0]["mode"] = mode;
      auto rig = load(g);
      REQUIRE(rig.ok());
      CHECK(rig->mesh.triangle_count() == 2);
    }
    TestGltf g = test::make_test_gltf();
    g.doc["meshes"][0]["primitives"][0].erase("indices");  // 4 vertices as a list: one triangle
    auto rig = load(g);
    REQUIRE(rig.ok());
    CHECK(rig->mesh.triangle_count() == 1);
  }
  SECTION("channels on non-joint nodes are reported, not applied") {
    TestGltf g = test::make_test_gltf();
    g.doc["animations"][0]["channels"][1]["target"]["node"] = 0;
    auto rig = load(g);
    REQUIRE(rig.ok());
    CHECK(rig->clips[0].tracks.size() == 1);
    bool noted = false;
    for (const auto& n : rig->report.notes) noted = noted || n.find("not joints (body)") != std::string::npos;
    CHECK(noted);
  }
  SECTION("the skinned mesh node's own transform does not move the skinned mesh (glTF spec)") {
    TestGltf g = test::make_test_gltf();
    g.doc["nodes"][0]["translation"] = {10.0, 0.0, 0.0};
    auto rig = load(g);
    REQUIRE(rig.ok());
    // The IBMs put every joint at its default pose without the node's transform (in the scene frame), so the
    // bind pose is C * inverse(IBM) with C = identity: the rest pose is the default pose (nothing to report)
    // and the rest mesh is the file's vertices, where the spec draws it. (With IBMs made for the node's frame
    // C is the node's world: gltf_skeleton.cpp.)
    CHECK(rig->report.bind_vs_default_joints == 0);
    bool noted = false;
    for (const auto& n : rig->report.notes)
      noted = noted || n.find("inverse bind matrices are in the scene frame") != std::string::npos;
    CHECK(noted);
    Matrix4dVector bind_world, world, skin;
    forward_kinematics(rig->skeleton, bind_pose(rig->skeleton), bind_world);
    forward_kinematics(rig->skeleton, default_pose(rig->skeleton), world);
    skinning_matrices(world, bind_world, skin);
    Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> p;
    linear_blend_skinning(rig->mesh, skin, p, nullptr);
    // In the default pose the spec's joint matrices world(j) * IBM(j) are the identity: the file's vertices.
    CHECK((p.row(2) - Eigen::RowVector3f(1, 2, 0)).norm() < 1e-5f);
    CHECK((rig->mesh.positions.row(2) - Eigen::RowVector3f(1, 2, 0)).norm() < 1e-5f);
  }
  SECTION("a rigid mesh below a joint is skinned to it with weight 1 and makes it deforming") {
    TestGltf g = test::make_test_gltf();
    nlohmann::json prim, mesh;
    prim["attributes"] = {{"POSITION", 0}};
    prim["indices"] = 3;
    mesh["name"] = "hat";
    mesh["primitives"] = nlohmann::json::array({prim});
    g.doc["meshes"].push_back(mesh);
    g.doc["nodes"].push_back({{"name", "hat"}, {"mesh", 1}, {"translation", {0.0, 0.0, 2.0}}});
    g.doc["nodes"][3]["children"] = {4};
    auto rig = load(g);
    REQUIRE(rig.ok());
    CHECK(rig->skeleton.deforming[2] == 1);
    CHECK(rig->report.rigid_mesh_vertices == 4);
    CHECK(rig->mesh.vertex_count() == 8);
    CHECK(rig->mesh.joints(4, 0) == 2);
    CHECK(rig->mesh.weights(4, 0) == 1.0f);
    // target's bind world is z = 1; the hat node adds z = 2.
    CHECK((rig->mesh.positions.row(6) - Eigen::RowVector3f(1, 2, 3)).norm() < 1e-6f);
  }
  SECTION("a non-joint node between two joints is folded into the child") {
    TestGltf g = test::make_test_gltf();
    // hip -> bend (non-joint, rotated 90 deg about x, offset 0.5 up) -> knee
    const double s = std::sqrt(0.5);
    g.doc["nodes"].push_back({{"name", "bend"}, {"children", {2}}, {"translation", {0.0, 0.5, 0.0}},
                              {"rotation", {s, 0.0, 0.0, s}}});
    g.doc["nodes"][1]["children"] = {4, 3};
    auto rig = load(g);
    REQUIRE(rig.ok());
    const Skeleton& sk = rig->skeleton;
    REQUIRE(sk.joint_count() == 3);
    const int knee = sk.find_name("knee");
    CHECK(sk.parents[knee] == sk.find_name("hip"));
    // Clip pose at t = 0.5 against FK written out by hand through the non-joint node.
    Matrix4dVector world;
    forward_kinematics(sk, sample_clip(sk, rig->clips[0], 0.5), world);
    Trs hip, bend, knee_local;
    hip.translation = Eigen::Vector3d(0, 0, 0);  // STEP: still the first key at t = 0.5
    bend.translation = Eigen::Vector3d(0, 0.5, 0);
    bend.rotation = Eigen::Quaterniond(s, s, 0, 0);
    knee_local.translation = Eigen::Vector3d(0, 1, 0);
    knee_local.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitZ()));
    const Eigen::Matrix4d expected = hip.matrix() * bend.matrix() * knee_local.matrix();
    CHECK((world[knee] - expected).cwiseAbs().maxCoeff() < 1e-9);
  }
}
