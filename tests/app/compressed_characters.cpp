// Issue 20: corpus characters compressed with the two common tools (versions pinned in
// tests/validator/package.json) reduce to the plans of the uncompressed files, and their takes export as
// uncompressed, validator-clean files with the original animations kept, and `record` says so.
//   - gltf-transform draco: KHR_draco_mesh_compression;
//   - gltfpack -cc: EXT_meshopt_compression + KHR_mesh_quantization. gltfpack also resamples animations at
//     30 Hz and quantizes their keys by default, which changes the sample poses themselves (the Wolf's plan
//     moves 14%); `-af 0 -ar 16 -at 24 -as 24` keeps the clips as they are, so that the comparison is about
//     the compressed geometry and what the importer decodes. `-kn` keeps named nodes (the plan names bones).
// Skipped when the corpus or Node.js is absent; a missing or differently versioned tool is a failure.
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io/gltf_compression_support.h"
#include "io/gltf_document.h"
#include "io/gltf_tools.h"
#include "io/gltf_validator_support.h"
#include "record_support.h"

using namespace tangible;

namespace {

nlohmann::json read_json_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

// `tangible reduce rig -o plan` with the default kit; the plan's position ratio (its headline error).
double reduce_position_ratio(const std::filesystem::path& rig, const std::filesystem::path& plan) {
  const test::Run r = test::run_tangible("reduce " + test::quote(rig) + " -o " + test::quote(plan) + " -q");
  INFO(r.output);
  REQUIRE(r.status == 0);
  return read_json_file(plan)["error"]["position_ratio"].get<double>();
}

std::vector<std::string> list_of(const nlohmann::json& doc, const char* key) {
  std::vector<std::string> v;
  if (doc.contains(key))
    for (const auto& e : doc[key]) v.push_back(e.get<std::string>());
  return v;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

struct Compressed {
  std::string tool;
  std::string extension;  // what the tool's output must carry, so that the test cannot pass on a plain file
};

}  // namespace

TEST_CASE("compressed corpus characters reduce like the uncompressed ones and export clean takes",
          "[compression][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!test::have_node()) TANGIBLE_SKIP("Node.js (node) is not installed: the compression tools cannot run");
  const std::filesystem::path dir = test::scratch_dir("compressed_characters");
  for (const char* model : {"KhronosFox/Fox.glb", "QuaterniusWolf/Wolf.glb"}) {
    const std::filesystem::path original = test::corpus_dir() / model;
    const std::string stem = original.stem().string();
    const double plain_ratio = reduce_position_ratio(original, dir / (stem + ".plan.json"));
    auto plain_doc = io::load_gltf_document(original.string());
    REQUIRE(plain_doc.ok());
    const size_t plain_animations = plain_doc->json["animations"].size();

    for (const Compressed& c : {Compressed{"draco", "KHR_draco_mesh_compression"},
                                Compressed{"gltfpack", "EXT_meshopt_compression"}}) {
      INFO(model << " compressed with " << c.tool);
      const std::filesystem::path packed = dir / (stem + "_" + c.tool + ".glb");
      std::filesystem::remove(packed);
      if (c.tool == "draco")
        test::gltf_transform("draco", original, packed);
      else
        test::gltfpack(original, packed, "-cc -af 0 -ar 16 -at 24 -as 24 -kn");
      // The file's own JSON (the loader decodes the compression and removes the extension).
      const nlohmann::json packed_json = test::split_glb_parts(test::read_file_bytes(packed)).doc;
      REQUIRE(contains(list_of(packed_json, "extensionsRequired"), c.extension));

      const double ratio = reduce_position_ratio(packed, dir / (stem + "_" + c.tool + ".plan.json"));
      CAPTURE(plain_ratio, ratio);
      CHECK(std::abs(ratio - plain_ratio) <= 0.01 * plain_ratio);

      const std::filesystem::path take = dir / (stem + "_" + c.tool + ".take.glb");
      const test::Run r = test::run_tangible("record " + test::quote(packed) + " --plan " +
                                             test::quote(dir / (stem + "_" + c.tool + ".plan.json")) +
                                             " --simulate --seconds 2 -o " + test::quote(take));
      INFO(r.output);
      REQUIRE(r.status == 0);
      CHECK(r.output.find("written uncompressed: the source's " + c.extension) != std::string::npos);
      test::check_gltf_validator_clean(take);
      auto take_doc = io::load_gltf_document(take.string());
      REQUIRE(take_doc.ok());
      CHECK(take_doc->json["animations"].size() == plain_animations + 1);  // the take, the originals kept
      CHECK_FALSE(contains(list_of(take_doc->json, "extensionsUsed"), c.extension));
    }
  }
}
