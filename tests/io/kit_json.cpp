#include "io/kit_json.h"

#include <fstream>

#include "core/device/kit.h"
#include "test_support.h"

using namespace tangible;

namespace {
std::string error_of(const std::string& text) {
  Result<Kit> k = io::parse_kit(text, "kit.json");
  return k ? std::string() : k.error();
}
}  // namespace

TEST_CASE("kit_json: bad kit files give an error naming the field", "[kit_json]") {
  CHECK(error_of("").find("kit.json: not valid JSON") == 0);
  CHECK(error_of("[1]") == "kit.json: expected a JSON object");
  CHECK(error_of(R"({"joints": 8})") == "kit.json: version: missing");
  CHECK(error_of(R"({"version": 9, "joints": 8})").find("kit.json: version: 9 is newer") == 0);
  CHECK(error_of(R"({"version": 1, "format": "x", "joints": 8})") == "kit.json: format: expected \"tangible-kit\"");
  CHECK(error_of(R"({"version": 1})") == "kit.json: joints: missing");
  CHECK(error_of(R"({"version": 1, "joints": -2})") == "kit.json: joints: expected an integer from 0 to 1000");
  CHECK(error_of(R"({"version": 1, "joints": 2.5})") == "kit.json: joints: expected an integer from 0 to 1000");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": {}})") == "kit.json: splitters: expected an array");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"count": 1}]})") ==
        "kit.json: splitters[0].name: expected a non-empty string");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "outlets": []}]})") ==
        "kit.json: splitters[0].count: expected an integer from 0 to 1000");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1, "outlets": []}]})") ==
        "kit.json: splitters[0].outlets: expected a non-empty array");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1,
        "outlets": [{"direction": [1, 0, 0]}, {"direction": [1, 0]}]}]})") ==
        "kit.json: splitters[0].outlets[1].direction: expected 3 numbers");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1,
        "outlets": [{"direction": [0, 0, 0]}]}]})") ==
        "kit.json: splitters[0].outlets[0].direction: must be a non-zero finite vector");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1,
        "outlets": [{"direction": [1, 0, 0], "twist_deg": "a"}]}]})") ==
        "kit.json: splitters[0].outlets[0].twist_deg: expected a number (degrees)");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1, "outlets": [{"direction": [1,0,0]}]},
        {"name": "Y", "count": 1, "outlets": [{"direction": [1,0,0]}]}]})") ==
        "kit.json: splitters[1].name: \"Y\" appears twice");
  Result<Kit> missing = io::read_kit("/nonexistent/kit.json");
  REQUIRE_FALSE(missing);
  CHECK(missing.error() == "/nonexistent/kit.json: cannot open the kit file");
}

TEST_CASE("kit_json: the shipped kits load and round-trip", "[kit_json]") {
  const auto dir = test::source_dir() / "assets" / "kits";
  Result<Kit> def = io::read_kit((dir / "default.json").string());
  REQUIRE(def);
  CHECK(def->joints == 8);
  REQUIRE(def->splitters.size() == 3);
  CHECK(def->splitters[0].name == "5-way");
  CHECK(def->splitters[0].outlet_directions.size() == 5);
  CHECK(def->splitters[1].name == "Y");
  CHECK(def->splitters[1].outlet_directions[0].isApprox(Eigen::Vector3d(0.5, 0.8660254037844386, 0.0)));
  CHECK(def->splitters[2].name == "H");
  for (const SplitterType& t : def->splitters) CHECK(t.count == 1);
  Result<Kit> paper = io::read_kit((dir / "paper-18.json").string());
  REQUIRE(paper);
  CHECK(paper->joints == 18);
  int splitters = 0;
  for (const SplitterType& t : paper->splitters) splitters += t.count;
  CHECK(splitters == 7);
  for (const char* name : {"small-5.json", "bench-8-2.json", "joints-only.json"}) CHECK(io::read_kit((dir / name).string()));

  const auto tmp = test::scratch_dir("kit_json") / "kit.json";
  REQUIRE(io::write_kit(*def, tmp.string()));
  Result<Kit> back = io::read_kit(tmp.string());
  REQUIRE(back);
  CHECK(back->name == def->name);
  CHECK(back->joints == def->joints);
  REQUIRE(back->splitters.size() == def->splitters.size());
  for (size_t t = 0; t < def->splitters.size(); ++t)
    for (size_t k = 0; k < def->splitters[t].outlet_directions.size(); ++k) {
      CHECK(back->splitters[t].outlet_directions[k].isApprox(def->splitters[t].outlet_directions[k]));
      CHECK(back->splitters[t].outlet_twists[k] == Approx(def->splitters[t].outlet_twists[k]).margin(1e-12));
    }
}
