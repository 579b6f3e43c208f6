// The project's device calibration (io/project_calibration.h): a damaged one first, then Calibrate ->
// save -> open, and Reset calibration -> save -> open.
#include "io/project_calibration.h"

#include "test_support.h"

using namespace tangible;

TEST_CASE("a project with a damaged calibration does not open, and says where", "[io][project][calibration]") {
  auto r = io::parse_project(R"({"format":"tangible-project","version":1,"character":"a.glb",
                                 "calibration":{"format":"tangible-calibration","version":1,"parts":[{"id":5}]}})",
                             "Dragon.tangible.json");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("Dragon.tangible.json: calibration"));
  io::Project p;
  p.calibration_json = "[1, 2]";
  CHECK_FALSE(io::project_calibration(p, "p.json").ok());
}

TEST_CASE("calibrate, save and open, then reset, save and open", "[io][project][calibration]") {
  const auto dir = test::scratch_dir("project_calibration_typed");
  const std::string path = (dir / "Fox.tangible.json").string();
  io::Project p;
  p.character = "Fox.glb";
  auto none = io::project_calibration(p, path);
  REQUIRE(none.ok());
  CHECK(none->parts.empty());

  DeviceCalibration cal;
  REQUIRE(calibrate_straight(cal, {{0x42, {0.5, -0.25, 0.125, 3.0}}}));
  io::set_project_calibration(p, cal);
  REQUIRE(io::write_project(p, path).ok());
  auto back = io::read_project(path);
  REQUIRE(back.ok());
  auto c = io::project_calibration(*back, path);
  REQUIRE(c.ok());
  REQUIRE(c->parts.count(0x42) == 1);
  CHECK(c->parts.at(0x42).zero[3] == Approx(3.0).margin(1e-12));

  io::set_project_calibration(*back, DeviceCalibration{});  // Reset calibration
  CHECK(back->calibration_json == "null");
  REQUIRE(io::write_project(*back, path).ok());
  auto reset = io::read_project(path);
  REQUIRE(reset.ok());
  auto r = io::project_calibration(*reset, path);
  REQUIRE(r.ok());
  CHECK(r->parts.empty());
}
