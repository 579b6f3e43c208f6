#include "io/kit_json.h"

#include <fstream>
#include <numbers>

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
  CHECK(error_of(R"({"version": 1, "format": "x", "joints": 8})") ==
        "kit.json: format: expected \"tangible-kit\"");
  CHECK(error_of(R"({"version": 1})") == "kit.json: joints: missing");
  CHECK(error_of(R"({"version": 1, "joints": -2})") ==
        "kit.json: joints: expected an integer from 0 to 1000");
  CHECK(error_of(R"({"version": 1, "joints": 2.5})") ==
        "kit.json: joints: expected an integer from 0 to 1000");
  CHECK(error_of(R"({"version": 1, "joints": 2, "splitters": {}})") ==
        "kit.json: splitters: expected an array");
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
  CHECK(
      error_of(
          R"({"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1, "outlets": [{"direction": [1,0,0]}]},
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
  for (const char* name : {"small-5.json", "bench-8-2.json", "joints-only.json"})
    CHECK(io::read_kit((dir / name).string()));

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

TEST_CASE("kit_json: the DIY kit's joint angles, end stops and link speed", "[kit_json]") {
  auto joint_error = [](const std::string& joint) {
    return error_of(R"({"version": 1, "joints": 2, "joint": )" + joint + "}");
  };
  CHECK(joint_error("[]") == "kit.json: joint: expected an object");
  CHECK(joint_error(R"({"angles": []})") ==
        "kit.json: joint.angles: expected a non-empty array of angle names");
  CHECK(joint_error(R"({"angles": ["twist3"]})") ==
        "kit.json: joint.angles[0]: expected one of \"twist1\", \"bend_a\", \"bend_b\", \"twist2\"");
  CHECK(joint_error(R"({"angles": ["bend_a", "bend_a"]})") ==
        "kit.json: joint.angles[1]: \"bend_a\" appears twice");
  CHECK(joint_error(R"({"angles": ["bend_a"], "limits_deg": {"bend_b": [-1, 1]}})") ==
        "kit.json: joint.limits_deg.bend_b: the joint has no such angle (joint.angles)");
  CHECK(joint_error(R"({"limits_deg": {"bend_b": [1]}})") ==
        "kit.json: joint.limits_deg.bend_b: expected [min, max] in degrees");
  CHECK(joint_error(R"({"limits_deg": {"bend_b": [10, 20]}})") ==
        "kit.json: joint.limits_deg.bend_b: expected -180 <= min <= 0 <= max <= 180 degrees");
  CHECK(joint_error(R"({"limits_deg": {"spin": [-1, 1]}})") ==
        "kit.json: joint.limits_deg.spin: not an angle (twist1, bend_a, bend_b, twist2)");
  CHECK(error_of(R"({"version": 1, "joints": 2, "link": {"baud": 250000.5}})") ==
        "kit.json: link.baud: expected an integer from 1200 to 4000000");
  CHECK(error_of(R"({"version": 1, "joints": 2, "link": 3})") == "kit.json: link: expected an object");
  CHECK(error_of(R"({"version": 1, "joints": 2, "housings": "moulded"})") ==
        "kit.json: housings: expected \"printed\" (bodies from `tangible parts`); leave it out for moulded parts");

  const auto dir = test::source_dir() / "assets" / "kits";
  Result<Kit> def = io::read_kit((dir / "default.json").string());
  REQUIRE(def);
  CHECK(def->joint.unrestricted());
  CHECK(def->link_baud == 230400);
  Result<Kit> diy = io::read_kit((dir / "diy.json").string());
  REQUIRE(diy);
  CHECK(diy->link_baud == 250000);
  CHECK(diy->printed_housings);
  CHECK_FALSE(def->printed_housings);
  CHECK(diy->joint.has_angle == std::array<bool, 4>{true, true, true, false});
  CHECK(diy->joint.max_angle[1] == Approx(75.0 * std::numbers::pi / 180.0));
  CHECK(diy->joint.min_angle[0] == Approx(-170.0 * std::numbers::pi / 180.0));
  for (const SplitterType& t : diy->splitters) CHECK(t.outlet_directions.size() <= 3);  // USART1..3

  const auto tmp = test::scratch_dir("kit_json_diy") / "diy.json";
  REQUIRE(io::write_kit(*diy, tmp.string()));
  Result<Kit> back = io::read_kit(tmp.string());
  REQUIRE(back);
  CHECK(back->link_baud == 250000);
  CHECK(back->printed_housings);
  CHECK(back->joint.has_angle == diy->joint.has_angle);
  for (int k = 0; k < 3; ++k) {
    CHECK(back->joint.min_angle[k] == Approx(diy->joint.min_angle[k]));
    CHECK(back->joint.max_angle[k] == Approx(diy->joint.max_angle[k]));
  }
  CHECK(io::kit_to_json_text(*def).find("\"joint\"") == std::string::npos);  // paper kits stay as they were
}
