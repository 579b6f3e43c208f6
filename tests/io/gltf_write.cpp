// write_gltf and GltfBuilder, directly: the .glb framing, the two .gltf buffer placements, an empty
// document, a refused extension, and a file read back by the one loader.
#include "io/gltf_write.h"

#include <cstring>
#include <fstream>
#include <iterator>

#include "io/gltf_document.h"
#include "test_support.h"

using namespace tangible;

namespace {

io::GltfBuilder two_accessor_gltf() {
  io::GltfBuilder b;
  b.doc["asset"] = {{"version", "2.0"}};
  b.add_float_accessor({0.0f, 0.5f, 1.0f}, 1, 0, true);                                // 12 bytes
  b.add_integer_accessor(std::vector<uint8_t>{1, 2, 3}, 1, io::kGltfUnsignedByte, 0);  // 3 bytes, padded
  return b;
}

uint32_t le32_at(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

std::string file_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

}  // namespace

TEST_CASE("write_gltf refuses an unknown extension and an unwritable folder", "[gltf_write]") {
  const auto dir = test::scratch_dir("gltf_write_bad");
  const Status s = io::write_gltf(two_accessor_gltf(), (dir / "x.fbx").string());
  REQUIRE_FALSE(s.ok());
  CHECK(s.error() == "x.fbx: unknown extension (want .glb, .gltf, .vrm or .vrma)");
  CHECK_FALSE(io::write_gltf(two_accessor_gltf(), (dir / "no/such/x.glb").string()).ok());
}

TEST_CASE("GltfBuilder aligns views and writes min/max", "[gltf_write]") {
  const io::GltfBuilder b = two_accessor_gltf();
  REQUIRE(b.bin.size() == 15);
  CHECK(b.doc["bufferViews"][1]["byteOffset"] == 12);
  CHECK(b.doc["accessors"][0]["min"][0] == 0.0);
  CHECK(b.doc["accessors"][0]["max"][0] == 1.0);
  CHECK(b.doc["accessors"][1]["componentType"] == io::kGltfUnsignedByte);
  CHECK_FALSE(b.doc["accessors"][1].contains("min"));
}

TEST_CASE("gltf_glb_bytes: a JSON chunk, a padded BIN chunk, and nothing else", "[gltf_write]") {
  auto bytes = io::gltf_glb_bytes(two_accessor_gltf(), "t.glb");
  REQUIRE(bytes.ok());
  REQUIRE(le32_at(*bytes, 0) == 0x46546C67u);
  CHECK(le32_at(*bytes, 8) == bytes->size());
  const uint32_t json_length = le32_at(*bytes, 12);
  CHECK(json_length % 4 == 0);
  const std::string json(bytes->begin() + 20, bytes->begin() + 20 + json_length);
  CHECK(json.find("\"buffers\":[{\"byteLength\":16}]") != std::string::npos);
  CHECK(le32_at(*bytes, 20 + json_length) == 16);
  CHECK(le32_at(*bytes, 24 + json_length) == 0x004E4942u);
  CHECK(bytes->size() == 28 + json_length + 16);

  io::GltfBuilder empty;
  empty.doc["asset"] = {{"version", "2.0"}};
  auto none = io::gltf_glb_bytes(empty, "e.glb");
  REQUIRE(none.ok());
  CHECK(none->size() == 20 + le32_at(*none, 12));  // no BIN chunk, no buffers entry
}

TEST_CASE("write_gltf: .gltf with the buffer beside it or embedded, read back by the loader",
          "[gltf_write]") {
  const auto dir = test::scratch_dir("gltf_write");
  REQUIRE(io::write_gltf(two_accessor_gltf(), (dir / "beside.gltf").string()).ok());
  CHECK(std::filesystem::file_size(dir / "beside.bin") == 16);
  CHECK(file_text(dir / "beside.gltf").find("\"uri\": \"beside.bin\"") != std::string::npos);
  REQUIRE(
      io::write_gltf(two_accessor_gltf(), (dir / "alone.gltf").string(), io::GltfBufferFile::kEmbedded).ok());
  CHECK_FALSE(std::filesystem::exists(dir / "alone.bin"));
  CHECK(file_text(dir / "alone.gltf").find("data:application/octet-stream;base64,") != std::string::npos);
  REQUIRE(io::write_gltf(two_accessor_gltf(), (dir / "bin.glb").string()).ok());
  for (const char* name : {"beside.gltf", "alone.gltf", "bin.glb"}) {
    INFO(name);
    CHECK_FALSE(std::filesystem::exists(dir / (std::string(name) + ".tmp")));
    auto doc = io::load_gltf_document((dir / name).string());
    REQUIRE(doc.ok());
    REQUIRE(doc->model.buffers.size() == 1);
    const std::vector<unsigned char>& data = doc->model.buffers[0].data;
    REQUIRE(data.size() >= 15);
    float f[3];
    std::memcpy(f, data.data(), 12);
    CHECK(f[1] == 0.5f);
    CHECK(data[14] == 3);
    // The loader's JSON is what was written; a pass-through of it writes the same data again.
    auto again = io::gltf_builder_from_document(*doc);
    REQUIRE(again.ok());
    CHECK(std::vector<uint8_t>(again->bin.begin(), again->bin.begin() + 15) ==
          std::vector<uint8_t>(data.begin(), data.begin() + 15));
    CHECK(again->doc["accessors"] == two_accessor_gltf().doc["accessors"]);
  }
}
