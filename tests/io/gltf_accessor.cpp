// read_accessor / check_accessor_format (io/gltf_accessor.h) directly on a loaded document.
#include "io/gltf_accessor.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "gltf_stage_support.h"

using namespace tangible;
using Catch::Matchers::Contains;

TEST_CASE("read_accessor refuses missing accessors, wrong formats and non-finite floats", "[gltf_accessor]") {
  test::TestGltf g = test::make_test_gltf();
  const io::GltfDocument doc = test::load_stage_document(g);
  auto missing = io::read_accessor(doc, 99, "user");
  REQUIRE_FALSE(missing.ok());
  CHECK_THAT(missing.error(), Contains("stage.gltf: accessors/99 (user): does not exist"));
  Status format =
      io::check_accessor_format(doc, 0, "user", {TINYGLTF_TYPE_VEC4}, {TINYGLTF_COMPONENT_TYPE_FLOAT});
  REQUIRE_FALSE(format.ok());
  CHECK_THAT(format.error(), Contains("accessors/0 (user)"));

  test::set_stage_float(g, 2, 5, std::numeric_limits<float>::quiet_NaN());  // WEIGHTS_0, vertex 1
  test::set_stage_float(g, 0, 1, std::numeric_limits<float>::infinity());   // POSITION, vertex 0
  const io::GltfDocument bad = test::load_stage_document(g);
  auto nan = io::read_accessor(bad, 2, "w");
  REQUIRE_FALSE(nan.ok());
  CHECK_THAT(nan.error(), Contains("element 1 is not a finite number (NaN)"));
  auto kept = io::read_accessor(bad, 2, "w", io::NonFinite::kKeepNaN);
  REQUIRE(kept.ok());
  CHECK(std::isnan(kept->at(1, 1)));
  auto inf = io::read_accessor(bad, 0, "p", io::NonFinite::kKeepNaN);
  REQUIRE_FALSE(inf.ok());
  CHECK_THAT(inf.error(), Contains("element 0 is not a finite number (infinity)"));
}

TEST_CASE("read_accessor decodes floats, integers and matrices", "[gltf_accessor]") {
  const io::GltfDocument doc = test::load_stage_document(test::make_test_gltf());
  auto pos = io::read_accessor(doc, 0, "POSITION");
  REQUIRE(pos.ok());
  CHECK(pos->count == 4);
  CHECK(pos->components == 3);
  CHECK_FALSE(pos->integer);
  CHECK(pos->at(2, 1) == 2.0);
  auto joints = io::read_accessor(doc, 1, "JOINTS_0");
  REQUIRE(joints.ok());
  CHECK(joints->integer);
  CHECK(joints->at(2, 0) == 1.0);
  auto ibm = io::read_accessor(doc, 4, "IBM");
  REQUIRE(ibm.ok());
  CHECK(ibm->components == 16);
  CHECK(ibm->at(1, 13) == -1.0);  // knee: column-major translation y
}
