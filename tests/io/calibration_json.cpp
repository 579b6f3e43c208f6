#include "io/calibration_json.h"

#include "test_support.h"

using namespace tangible;

TEST_CASE("calibration JSON rejects malformed files", "[calibration_json]") {
  for (const char* bad : {"", "[]", "{\"format\":\"x\",\"version\":1,\"parts\":[]}",
                          "{\"format\":\"tangible-calibration\",\"version\":2,\"parts\":[]}",
                          "{\"format\":\"tangible-calibration\",\"version\":1,\"parts\":[{\"id\":\"0\","
                          "\"zero_degrees\":[0,0,0,0],\"polarity\":[1,1,1,1]}]}",
                          "{\"format\":\"tangible-calibration\",\"version\":1,\"parts\":[{\"id\":\"zz\","
                          "\"zero_degrees\":[0,0,0,0],\"polarity\":[1,1,1,1]}]}",
                          "{\"format\":\"tangible-calibration\",\"version\":1,\"parts\":[{\"id\":\"1f\","
                          "\"zero_degrees\":[0,0,0],\"polarity\":[1,1,1,1]}]}",
                          "{\"format\":\"tangible-calibration\",\"version\":1,\"parts\":[{\"id\":\"1f\","
                          "\"zero_degrees\":[0,0,0,0],\"polarity\":[1,1,2,1]}]}"}) {
    INFO(bad);
    auto r = io::parse_calibration(bad, "p.json");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().rfind("p.json", 0) == 0);
  }
  CHECK_FALSE(io::read_calibration("/nonexistent.json").ok());
}

TEST_CASE("calibration JSON round-trips", "[calibration_json]") {
  DeviceCalibration c;
  REQUIRE(calibrate_straight(c, {{0xdeadbeef, {0.1, 0.2, -0.3, 3.0}}, {42, {0, 0, 0, 0}}}));
  c.parts[42].polarity[3] = -1;
  const auto path = test::scratch_dir("calibration_json") / "cal.json";
  REQUIRE(io::write_calibration(c, path.string()));
  auto back = io::read_calibration(path.string());
  REQUIRE(back.ok());
  REQUIRE(back->parts.size() == 2);
  CHECK(back->parts.at(0xdeadbeef).zero[3] == Approx(3.0));
  CHECK(back->parts.at(42).polarity[3] == -1);
}
