// read_skin_weight_rows (io/gltf_skin_weights.h) directly: the weight rules and the repair of unusable
// rows (all NaN or zero) from a neighbour.
#include "io/gltf_skin_weights.h"

#include <catch2/catch.hpp>
#include <limits>

#include "gltf_stage_support.h"

using namespace tangible;
using Catch::Matchers::Contains;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}

TEST_CASE("read_skin_weight_rows refuses infinite weights and joint indices out of range",
          "[gltf_skin_weights]") {
  test::TestGltf g = test::make_test_gltf();
  test::set_stage_float(g, 2, 0, std::numeric_limits<float>::infinity());
  auto inf = io::read_skin_weight_rows(test::load_stage_document(g), 0, 0);
  REQUIRE_FALSE(inf.ok());
  CHECK_THAT(inf.error(), Contains("element 0 is not a finite number (infinity)"));
  g = test::make_test_gltf();
  const size_t joints_at = g.doc["bufferViews"][1]["byteOffset"].get<size_t>();
  g.bin[joints_at + 4 * 2] = 9;  // vertex 2, weight 1
  auto range = io::read_skin_weight_rows(test::load_stage_document(g), 0, 0);
  REQUIRE_FALSE(range.ok());
  CHECK_THAT(range.error(), Contains("joint index 9 at vertex 2 is out of range for skins/0 (3 joints)"));
}

TEST_CASE("read_skin_weight_rows renormalises and repairs unusable rows from a neighbour",
          "[gltf_skin_weights]") {
  const test::TestGltf plain = test::make_test_gltf();
  auto rows = io::read_skin_weight_rows(test::load_stage_document(plain), 0, 0);
  REQUIRE(rows.ok());
  CHECK(rows->renormalised == 1);  // vertex 3 sums to 0.5
  CHECK(rows->repaired() == 0);
  CHECK(rows->weighted == std::vector<uint8_t>{1, 1, 0});

  test::TestGltf g = test::make_test_gltf();
  for (int c = 0; c < 4; ++c) test::set_stage_float(g, 2, 12 + c, kNaN);  // vertex 3: all NaN
  test::set_stage_float(g, 2, 5, kNaN);                                   // vertex 1: one NaN entry
  rows = io::read_skin_weight_rows(test::load_stage_document(g), 0, 0);
  REQUIRE(rows.ok());
  CHECK(rows->partial_nan == 1);
  CHECK(rows->weights[1][0] == 1.0f);
  // Vertex 3 shares edges with 0 (hip) and 2 (knee); 2 at (1, 2) is nearer to (0, 2) than 0 at the origin.
  CHECK(rows->by_edges == 1);
  CHECK(rows->joints[3][0] == 1);
  CHECK(rows->weights[3][0] == 1.0f);
  CHECK(rows->renormalised == 2);  // the partly-NaN row and the repaired one

  // All rows unusable: every vertex bound to the joint at or above the mesh node (none: the skin's first).
  test::TestGltf none = test::make_test_gltf();
  for (int k = 0; k < 16; ++k) test::set_stage_float(none, 2, k, 0.0f);
  rows = io::read_skin_weight_rows(test::load_stage_document(none), 0, 0);
  REQUIRE(rows.ok());
  CHECK(rows->to_node_joint == 4);
  CHECK(rows->weighted == std::vector<uint8_t>{1, 0, 0});
}

TEST_CASE("read_skin_weight_rows repairs by distance when no edge leads to a weighted vertex",
          "[gltf_skin_weights]") {
  test::TestGltf g = test::make_test_gltf();
  g.doc["meshes"][0]["primitives"][0]["mode"] = 0;  // points: no edges
  for (int c = 0; c < 4; ++c) test::set_stage_float(g, 2, 12 + c, 0.0f);
  auto rows = io::read_skin_weight_rows(test::load_stage_document(g), 0, 0);
  REQUIRE(rows.ok());
  CHECK(rows->by_distance == 1);
  CHECK(rows->joints[3][0] == 1);  // vertex 2 (knee) at distance 1, vertex 0 at 2
}
