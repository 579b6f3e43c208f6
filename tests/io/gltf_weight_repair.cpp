// Weight repair on a real character (issue 20): the corpus Fox with a few vertices' weights made NaN or zero
// opens, says which repair rule applied to how many vertices, and its take export writes the repaired
// weights (re-imported, every vertex has the weights the import used) and passes the Khronos validator.
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "gltf_compression_support.h"
#include "gltf_validator_support.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_import.h"
#include "dense_weights.h"
#include "test_support.h"

using namespace tangible;
using Catch::Matchers::Contains;

namespace {

std::string all_notes(const Rig& rig) {
  std::string all;
  for (const std::string& n : rig.report.notes) all += n + "\n";
  return all;
}

using test::dense_weights;

// The float at component c of vertex v of a VEC4 float accessor, in the GLB's BIN chunk.
float* weight_entry(test::GlbParts& glb, int accessor, int v, int c) {
  const nlohmann::json& a = glb.doc["accessors"][accessor];
  const nlohmann::json& view = glb.doc["bufferViews"][a["bufferView"].get<int>()];
  const size_t stride = view.value("byteStride", size_t(16));
  const size_t at = view.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0)) + v * stride + 4 * c;
  REQUIRE(at + 4 <= glb.bin.size());
  return reinterpret_cast<float*>(glb.bin.data() + at);  // GLB chunks are 4-byte aligned
}

// Vertices that share a triangle with v (v excluded).
std::vector<int> triangle_mates(const Rig& rig, int v) {
  std::vector<int> mates;
  const auto& idx = rig.mesh.indices;
  for (size_t t = 0; t + 2 < idx.size(); t += 3)
    for (int k = 0; k < 3; ++k)
      if (int(idx[t + k]) == v)
        for (int o = 1; o < 3; ++o) mates.push_back(int(idx[t + (k + o) % 3]));
  return mates;
}

// A smooth take: every joint swings about a per-joint axis around its default rotation.
Take swing_take(const Skeleton& s) {
  Take t;
  t.name = "repaired swing";
  for (int k = 0; k < 5; ++k) {
    TakeKey key;
    key.time = 0.25 * k;
    for (int j = 0; j < s.joint_count(); ++j) {
      const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(j + 1.0), std::cos(2.0 * j), 0.5).normalized();
      key.rotations.push_back(s.default_local[j].rotation *
                              Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * std::sin(2.0 * key.time + j), axis)));
    }
    for (int r : s.roots()) key.root_translations.push_back(s.default_local[r].translation);
    t.keys.push_back(std::move(key));
  }
  return t;
}

}  // namespace

TEST_CASE("a corpus character with NaN and zero weights opens repaired and exports validator-clean",
          "[gltf_import][gltf_animation_export][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const std::filesystem::path source = test::corpus_dir() / "KhronosFox/Fox.glb";
  auto plain = io::import_gltf(source.string());
  REQUIRE(plain.ok());
  test::GlbParts glb = test::split_glb_parts(test::read_file_bytes(source));
  const nlohmann::json& prim = glb.doc["meshes"][0]["primitives"][0];
  REQUIRE(glb.doc["meshes"].size() == 1);
  REQUIRE(glb.doc["meshes"][0]["primitives"].size() == 1);  // glTF vertex v is the rig's vertex v
  const int weights = prim["attributes"]["WEIGHTS_0"].get<int>();
  REQUIRE(glb.doc["accessors"][weights]["componentType"] == 5126);  // FLOAT
  const int nv = plain->mesh.vertex_count();
  REQUIRE(nv == glb.doc["accessors"][weights]["count"].get<int>());

  // Vertices far apart on the mesh (no two share a triangle): three all-NaN rows, one all-zero row, and one
  // row whose largest weight (of at least two) is NaN.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<int> all_nan = {30, 300, 900}, all_zero = {1500};
  for (int v : all_nan)
    for (int c = 0; c < 4; ++c) *weight_entry(glb, weights, v, c) = nan;
  for (int v : all_zero)
    for (int c = 0; c < 4; ++c) *weight_entry(glb, weights, v, c) = 0.0f;
  int partial = -1, partial_joint = -1;
  for (int v = 600; v < nv && partial < 0; ++v) {
    Eigen::VectorXd w = dense_weights(*plain, v);
    if ((w.array() > 0.05).count() < 2) continue;
    partial = v;
    w.maxCoeff(&partial_joint);
    int largest = 0;
    for (int c = 1; c < 4; ++c)
      if (*weight_entry(glb, weights, v, c) > *weight_entry(glb, weights, v, largest)) largest = c;
    *weight_entry(glb, weights, v, largest) = nan;
  }
  REQUIRE(partial >= 0);
  const auto dir = test::scratch_dir("weight_repair_fox");
  const std::filesystem::path broken = dir / "Fox_nan_weights.glb";
  {
    const std::vector<unsigned char> bytes = test::join_glb_parts(glb);
    std::ofstream(broken, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }

  // Invalid first: the same file with a NaN position is refused, naming the accessor.
  {
    test::GlbParts bad = glb;
    *weight_entry(bad, prim["attributes"]["POSITION"].get<int>(), 7, 1) = nan;  // VEC3: entry 7 * 12 + 4
    auto refused = io::import_gltf_from_memory(test::join_glb_parts(bad), "Fox_nan_position.glb");
    REQUIRE_FALSE(refused.ok());
    CHECK_THAT(refused.error(), Contains("Fox_nan_position.glb: "));
    CHECK_THAT(refused.error(), Contains("POSITION"));
    CHECK_THAT(refused.error(), Contains("not a finite number (NaN)"));
  }

  auto rig = io::import_gltf(broken.string());
  INFO((rig.ok() ? std::string("opened") : rig.error()));
  REQUIRE(rig.ok());
  INFO("notes:\n" << all_notes(*rig));
  CHECK_THAT(all_notes(*rig), Contains("4 vertices have no usable weight (all NaN or zero); repaired: 4 from "
                                       "their nearest weighted neighbour by mesh edges, 0 from the nearest "
                                       "weighted vertex by distance, 0 bound rigidly"));
  CHECK_THAT(all_notes(*rig), Contains("1 vertices have some NaN weights; renormalised over their finite weights"));
  CHECK(rig->report.renormalised_weights == plain->report.renormalised_weights + 5);
  for (int v = 0; v < nv; ++v) {
    REQUIRE(rig->mesh.weights.row(v).allFinite());
    REQUIRE(std::abs(rig->mesh.weights.row(v).sum() - 1.0f) < 1e-5f);
  }
  // A repaired row is the row of a vertex it shares a triangle with (the Fox has no shared vertices: each
  // vertex's only mesh edges go to the two other corners of its triangle).
  for (int v : {all_nan[0], all_nan[1], all_nan[2], all_zero[0]}) {
    INFO("vertex " << v);
    bool from_mate = false;
    for (int u : triangle_mates(*plain, v))
      from_mate = from_mate || (dense_weights(*rig, v) - dense_weights(*plain, u)).cwiseAbs().maxCoeff() == 0;
    CHECK(from_mate);
  }
  // The partly-NaN row: the other weights, renormalised.
  Eigen::VectorXd expected = dense_weights(*plain, partial);
  expected[partial_joint] = 0;
  expected /= expected.sum();
  CHECK((dense_weights(*rig, partial) - expected).cwiseAbs().maxCoeff() < 1e-6);
  // Every other vertex is untouched.
  std::vector<uint8_t> modified(nv, 0);
  for (int v : {all_nan[0], all_nan[1], all_nan[2], all_zero[0], partial}) modified[v] = 1;
  double untouched = 0;
  for (int v = 0; v < nv; ++v)
    if (!modified[v]) untouched = std::max(untouched, (dense_weights(*rig, v) - dense_weights(*plain, v)).cwiseAbs().maxCoeff());
  CHECK(untouched == 0);

  // The take export writes the repaired weights and passes the validator.
  const std::filesystem::path out = dir / "Fox_take.glb";
  auto exported = io::export_gltf_with_takes(*rig, {swing_take(rig->skeleton)}, out.string());
  INFO((exported.ok() ? std::string("exported") : exported.error()));
  REQUIRE(exported.ok());
  std::string repairs;
  for (const std::string& r : exported->repairs) repairs += r + "\n";
  INFO("repairs:\n" << repairs);
  CHECK_THAT(repairs, Contains("meshes/0/primitives/0: skin weights of 5 vertices renormalised"));
  test::check_gltf_validator_clean(out);
  auto back = io::import_gltf(out.string());
  INFO((back.ok() ? std::string("re-imported") : back.error()));
  REQUIRE(back.ok());
  CHECK(back->clips.size() == plain->clips.size() + 1);
  CHECK(all_notes(*back).find("no usable weight") == std::string::npos);
  CHECK(all_notes(*back).find("NaN") == std::string::npos);
  REQUIRE(back->mesh.vertex_count() == nv);
  double worst = 0;
  for (int v = 0; v < nv; ++v)
    worst = std::max(worst, (dense_weights(*back, v) - dense_weights(*rig, v)).cwiseAbs().maxCoeff());
  CHECK(worst < 1e-6);
}
