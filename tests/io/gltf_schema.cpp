// check_gltf_schema (io/gltf_schema.h) on JSON alone: types, required properties, index ranges, and the
// compression extensions' fields.
#include "io/gltf_schema.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace tangible;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {
std::string schema_error(const json& doc) {
  Status st = io::check_gltf_schema(doc);
  return st.ok() ? std::string("ok") : st.error();
}
json minimal_doc() {
  return json::parse(R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 8}],
    "bufferViews": [{"buffer": 0, "byteLength": 8}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]})");
}
}  // namespace

TEST_CASE("check_gltf_schema refuses wrong types, missing properties and indices out of range",
          "[gltf_schema]") {
  CHECK_THAT(schema_error(json::array()), Contains("not an object"));
  CHECK_THAT(schema_error(json::object()), Contains("document: required property \"asset\" is missing"));
  json d = minimal_doc();
  d["accessors"][0]["bufferView"] = 3;
  CHECK_THAT(schema_error(d), Contains("accessors/0/bufferView: index 3 out of range (bufferViews has 1)"));
  d = minimal_doc();
  d["accessors"][0]["type"] = "VEC5";
  CHECK_THAT(schema_error(d), Contains("accessors/0/type: expected one of SCALAR,"));
  d = minimal_doc();
  d["meshes"][0]["primitives"][0].erase("attributes");
  CHECK_THAT(schema_error(d), Contains("meshes/0/primitives/0: required property \"attributes\" is missing"));
  d = minimal_doc();
  d["bufferViews"][0]["byteStride"] = 6;
  CHECK_THAT(schema_error(d), Contains("bufferViews/0/byteStride: expected a byteStride in 4..252"));
}

TEST_CASE("check_gltf_schema checks the Draco and meshopt extension fields", "[gltf_schema]") {
  json d = minimal_doc();
  d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
      {"bufferView", 5}, {"attributes", {{"POSITION", 0}}}};
  CHECK_THAT(schema_error(d), Contains("KHR_draco_mesh_compression/bufferView: index 5 out of range"));
  d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
      {"bufferView", 0}, {"attributes", {{"POSITION", -1}}}};
  CHECK_THAT(schema_error(d),
             Contains("KHR_draco_mesh_compression/attributes/POSITION: expected a non-negative integer"));
  d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {{"bufferView", 0}};
  CHECK_THAT(schema_error(d), Contains("required property \"attributes\" is missing"));
  d = minimal_doc();
  json meshopt = {{"buffer", 0}, {"byteLength", 4}, {"byteStride", 4}, {"count", 2}, {"mode", "ATTRIBUTES"}};
  d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = meshopt;
  CHECK(schema_error(d) == "ok");
  d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["filter"] = "SQUASH";
  CHECK_THAT(
      schema_error(d),
      Contains("EXT_meshopt_compression/filter: expected one of NONE,OCTAHEDRAL,QUATERNION,EXPONENTIAL"));
  d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = meshopt;
  d["bufferViews"][0]["extensions"]["EXT_meshopt_compression"].erase("count");
  CHECK_THAT(schema_error(d), Contains("EXT_meshopt_compression: required property \"count\" is missing"));
  d = minimal_doc();
  d["buffers"][0]["extensions"]["EXT_meshopt_compression"] = {{"fallback", "yes"}};
  CHECK_THAT(schema_error(d),
             Contains("buffers/0/extensions/EXT_meshopt_compression/fallback: expected a boolean"));
}

TEST_CASE("check_gltf_schema accepts a minimal document and empty top-level arrays", "[gltf_schema]") {
  CHECK(schema_error(minimal_doc()) == "ok");
  json d = minimal_doc();
  d["materials"] = json::array();
  CHECK(schema_error(d) == "ok");
}
