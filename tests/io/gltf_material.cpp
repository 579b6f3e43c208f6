// The material stage (io/gltf_material.h) and the appearance stage (io/gltf_primitive_look.h) through
// import_gltf: base colour textures from GLB buffer views, data: URIs and external files, samplers, factors,
// alpha modes, doubleSided, TEXCOORD_n and COLOR_0; unusable textures are warnings, never failed loads.
#include <fstream>

#include "gltf_test_file.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;
using nlohmann::json;

namespace {

// A 2 x 2 RGBA PNG: rows from the top (200,60,30,255) (40,180,90,255) / (70,90,220,255) (230,210,40,128).
const std::vector<unsigned char> kPng = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00,
    0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x72, 0xb6, 0x0d, 0x24, 0x00,
    0x00, 0x00, 0x1b, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0x38, 0x61, 0x23, 0xf7, 0x5f, 0x63, 0x4b,
    0xd4, 0x7f, 0x06, 0xb7, 0xa8, 0x3b, 0xff, 0x9f, 0x5d, 0xd2, 0x68, 0x00, 0x00, 0x4e, 0xc1, 0x09, 0x32,
    0x4e, 0x70, 0x5e, 0xad, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
const std::vector<uint8_t> kPngPixels = {200, 60, 30, 255, 40, 180, 90, 255, 70, 90, 220, 255, 230, 210, 40, 128};

// The test quad with TEXCOORD_0, a material using texture 0 (sampler 0, image 0) and no image yet.
test::TestGltf textured_gltf() {
  test::TestGltf g = test::make_test_gltf();
  const std::vector<float> uv = {0, 1, 1, 1, 1, 0, 0, 0};
  const int acc = g.add_accessor(uv, 5126, "VEC2", 4);
  g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = acc;
  g.doc["meshes"][0]["primitives"][0]["material"] = 0;
  g.doc["materials"] = json::array({{{"name", "skin"},
                                     {"pbrMetallicRoughness",
                                      {{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}}, {"baseColorTexture", {{"index", 0}}}}},
                                     {"alphaMode", "MASK"},
                                     {"alphaCutoff", 0.3},
                                     {"doubleSided", true}}});
  g.doc["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9984}, {"wrapS", 33071}, {"wrapT", 33648}}});
  g.doc["textures"] = json::array({{{"sampler", 0}, {"source", 0}}});
  return g;
}

// The image as a buffer view of the (GLB) buffer.
void embed_png(test::TestGltf& g, const std::vector<unsigned char>& bytes) {
  while (g.bin.size() % 4) g.bin.push_back(0);
  const size_t offset = g.bin.size();
  g.bin.insert(g.bin.end(), bytes.begin(), bytes.end());
  g.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size()}});
  g.doc["images"] = json::array({{{"mimeType", "image/png"}, {"bufferView", g.doc["bufferViews"].size() - 1}}});
}

Result<Rig> import_glb(const test::TestGltf& g, const io::ImportOptions& options = {}) {
  return io::import_gltf_from_memory(g.glb_bytes(), "textured.glb", options);
}

void check_no_texture(const Rig& rig, const std::string& warning_part) {
  REQUIRE(rig.report.warnings.size() == 1);
  CHECK_THAT(rig.report.warnings[0], Catch::Contains(warning_part));
  CHECK_THAT(rig.report.warnings[0], Catch::Contains("the material shows its base colour factor") ||
                                         Catch::Contains("the part shows its base colour factor"));
  REQUIRE(rig.mesh.parts.size() == 1);
  CHECK(rig.mesh.parts[0].base_color_image == -1);
  CHECK(rig.mesh.parts[0].base_color == Eigen::Vector4f(0.5f, 0.25f, 1.0f, 1.0f));  // the rest of the look stays
}

}  // namespace

TEST_CASE("an unusable base colour texture is a warning, never a failed load", "[gltf_import][material]") {
  test::TestGltf g = textured_gltf();
  SECTION("external image file missing") {
    g.doc["images"] = json::array({{{"uri", "missing.png"}}});
    const auto dir = test::scratch_dir("gltf_material_missing");
    const auto path = dir / "textured.gltf";
    const auto bytes = g.gltf_bytes();
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    auto rig = io::import_gltf(path.string());
    INFO(rig.error());
    REQUIRE(rig.ok());
    check_no_texture(*rig, "textured.gltf: materials/0/pbrMetallicRoughness/baseColorTexture: textures/0: "
                           "images/0 \"missing.png\" cannot be read");
  }
  SECTION("corrupt image bytes") {
    embed_png(g, std::vector<unsigned char>(kPng.begin(), kPng.begin() + 40));  // truncated
    auto rig = import_glb(g);
    REQUIRE(rig.ok());
    check_no_texture(*rig, "images/0 (image/png) cannot be decoded");
  }
  SECTION("not an image at all") {
    embed_png(g, std::vector<unsigned char>(64, 0x41));
    auto rig = import_glb(g);
    REQUIRE(rig.ok());
    check_no_texture(*rig, "cannot be decoded");
  }
  SECTION("a data: URI of a type tinygltf does not decode") {
    g.doc["images"] = json::array({{{"uri", "data:image/webp;base64,UklGRg=="}}});
    auto rig = io::import_gltf_from_memory(g.gltf_bytes(), "textured.gltf");
    INFO(rig.error());
    REQUIRE(rig.ok());
    check_no_texture(*rig, "data:image/webp");
  }
  SECTION("a texture with no PNG or JPEG source") {
    embed_png(g, kPng);
    g.doc["textures"][0].erase("source");
    g.doc["textures"][0]["extensions"] = {{"EXT_texture_webp", {{"source", 0}}}};
    auto rig = import_glb(g);
    INFO(rig.error());
    REQUIRE(rig.ok());
    check_no_texture(*rig, "textures/0 has no PNG or JPEG source (only EXT_texture_webp)");
  }
  SECTION("the primitive lacks the texture's coordinate set") {
    embed_png(g, kPng);
    g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1;
    auto rig = import_glb(g);
    REQUIRE(rig.ok());
    check_no_texture(*rig, "meshes/0/primitives/0: has no TEXCOORD_1");
  }
}

TEST_CASE("malformed texture coordinates and colours are errors like any attribute", "[gltf_import][material]") {
  test::TestGltf g = textured_gltf();
  embed_png(g, kPng);
  SECTION("TEXCOORD_0 of the wrong type") {
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 0;  // POSITION's VEC3
    auto rig = import_glb(g);
    REQUIRE_FALSE(rig.ok());
    CHECK_THAT(rig.error(), Catch::Contains("attributes/TEXCOORD_0"));
  }
  SECTION("COLOR_0 with too few elements") {
    const int acc = g.add_accessor(std::vector<float>{1, 0, 0, 1, 0, 0}, 5126, "VEC3", 2);
    g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = acc;
    auto rig = import_glb(g);
    REQUIRE_FALSE(rig.ok());
    CHECK_THAT(rig.error(), Catch::Contains("COLOR_0") && Catch::Contains("has 2 elements but POSITION has 4"));
  }
}

TEST_CASE("base colour: texture from a GLB buffer view, sampler, factor, alpha mode, sides", "[gltf_import][material]") {
  test::TestGltf g = textured_gltf();
  embed_png(g, kPng);
  // COLOR_0 as normalized unsigned bytes, three components.
  const int colors = g.add_accessor(std::vector<uint8_t>{255, 0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 255, 255, 255, 0},
                                    5121, "VEC3", 4);
  g.doc["bufferViews"].back()["byteStride"] = 4;
  g.doc["accessors"][colors]["normalized"] = true;
  g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = colors;
  auto rig = import_glb(g);
  INFO(rig.error());
  REQUIRE(rig.ok());
  CHECK(rig->report.warnings.empty());
  const SkinnedMesh& m = rig->mesh;
  REQUIRE(m.images.size() == 1);
  CHECK(m.images[0].width == 2);
  CHECK(m.images[0].height == 2);
  CHECK(m.images[0].rgba == kPngPixels);  // rows from the top, sRGB bytes as stored
  REQUIRE(m.parts.size() == 1);
  const MeshPart& p = m.parts[0];
  CHECK(p.name == "quad / skin");
  CHECK(p.base_color_image == 0);
  CHECK(p.base_color == Eigen::Vector4f(0.5f, 0.25f, 1.0f, 1.0f));
  CHECK(p.alpha_mode == AlphaMode::kMask);
  CHECK(p.alpha_cutoff == Approx(0.3f));
  CHECK(p.double_sided);
  CHECK(p.base_color_sampler.mag_filter == TextureFilter::kNearest);
  CHECK(p.base_color_sampler.min_filter == TextureFilter::kNearest);
  CHECK(p.base_color_sampler.min_mipmap == TextureMipmap::kNearest);
  CHECK(p.base_color_sampler.wrap_s == TextureWrap::kClampToEdge);
  CHECK(p.base_color_sampler.wrap_t == TextureWrap::kMirroredRepeat);
  REQUIRE(m.texcoords.rows() == 4);
  CHECK(m.texcoords.row(0) == Eigen::RowVector2f(0, 1));
  CHECK(m.texcoords.row(2) == Eigen::RowVector2f(1, 0));
  REQUIRE(m.colors.rows() == 4);
  CHECK(m.colors.row(0) == Eigen::RowVector4f(1, 0, 0, 1));
  CHECK(m.colors.row(3) == Eigen::RowVector4f(1, 1, 1, 1));
}

TEST_CASE("base colour images from data: URIs and external files decode alike", "[gltf_import][material]") {
  test::TestGltf g = textured_gltf();
  SECTION("data: URI") {
    g.doc["images"] = json::array({{{"uri", "data:image/png;base64," + test::base64(kPng)}}});
    auto rig = io::import_gltf_from_memory(g.gltf_bytes(), "textured.gltf");
    INFO(rig.error());
    REQUIRE(rig.ok());
    REQUIRE(rig->mesh.images.size() == 1);
    CHECK(rig->mesh.images[0].rgba == kPngPixels);
  }
  SECTION("external file next to the .gltf") {
    g.doc["images"] = json::array({{{"uri", "skin%20texture.png"}}});  // URIs are percent-encoded
    const auto dir = test::scratch_dir("gltf_material_external");
    std::ofstream(dir / "skin texture.png", std::ios::binary).write(reinterpret_cast<const char*>(kPng.data()), kPng.size());
    const auto bytes = g.gltf_bytes();
    std::ofstream(dir / "textured.gltf", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    auto rig = io::import_gltf((dir / "textured.gltf").string());
    INFO(rig.error());
    REQUIRE(rig.ok());
    CHECK(rig->report.warnings.empty());
    REQUIRE(rig->mesh.images.size() == 1);
    CHECK(rig->mesh.images[0].rgba == kPngPixels);
  }
}

TEST_CASE("images are decoded once, and only when the mesh is wanted", "[gltf_import][material]") {
  test::TestGltf g = textured_gltf();
  embed_png(g, kPng);
  g.doc["materials"].push_back(g.doc["materials"][0]);  // a second material on the same texture
  g.doc["materials"][1]["name"] = "skin 2";
  json second = g.doc["meshes"][0]["primitives"][0];
  second["material"] = 1;
  g.doc["meshes"][0]["primitives"].push_back(second);
  auto rig = import_glb(g);
  REQUIRE(rig.ok());
  CHECK(rig->mesh.images.size() == 1);
  REQUIRE(rig->mesh.parts.size() == 2);
  CHECK(rig->mesh.parts[1].base_color_image == 0);
  io::ImportOptions no_mesh;
  no_mesh.load_mesh = false;
  auto skeleton_only = import_glb(g, no_mesh);
  REQUIRE(skeleton_only.ok());
  CHECK(skeleton_only->mesh.images.empty());
}

TEST_CASE("a primitive without a material keeps the neutral look", "[gltf_import][material]") {
  const test::TestGltf g = test::make_test_gltf();
  auto rig = import_glb(g);
  REQUIRE(rig.ok());
  REQUIRE(rig->mesh.parts.size() == 1);
  const MeshPart& p = rig->mesh.parts[0];
  CHECK(p.base_color_image == -1);
  CHECK(p.alpha_mode == AlphaMode::kOpaque);
  CHECK_FALSE(p.double_sided);
  CHECK(rig->mesh.texcoords.rows() == 0);
  CHECK(rig->mesh.colors.rows() == 0);
}
