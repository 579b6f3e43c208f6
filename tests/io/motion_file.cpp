#include "io/motion_file.h"

#include <fstream>
#include <numbers>

#include "test_support.h"

using namespace tangible;

TEST_CASE("motion file: bad files are rejected with the file and line", "[io][motion_file]") {
  const auto dir = test::scratch_dir("motion_file");
  CHECK(!io::read_motion_file((dir / "absent.txt").string(), 2).ok());
  std::ofstream(dir / "short.txt") << "0 1 2 3\n";
  auto m = io::read_motion_file((dir / "short.txt").string(), 2);
  REQUIRE(!m.ok());
  CHECK(m.error().find("short.txt:1") != std::string::npos);
  std::ofstream(dir / "word.txt") << "0 1 2 3 x\n";
  CHECK(!io::read_motion_file((dir / "word.txt").string(), 1).ok());
  std::ofstream(dir / "back.txt") << "1 0 0 0 0\n0.5 0 0 0 0\n";
  auto back = io::read_motion_file((dir / "back.txt").string(), 1);
  REQUIRE(!back.ok());
  CHECK(back.error().find("back.txt:2") != std::string::npos);
  std::ofstream(dir / "empty.txt") << "# nothing\n";
  CHECK(!io::read_motion_file((dir / "empty.txt").string(), 1).ok());
}

TEST_CASE("motion file: poses in degrees, times from zero", "[io][motion_file]") {
  const auto dir = test::scratch_dir("motion_file_ok");
  std::ofstream(dir / "ok.txt")
      << "# t, then 4 angles per joint\n2, 10 20 30 40  0 0 0 -90\n3 0 0 0 0 0 0 0 0\n";
  auto m = io::read_motion_file((dir / "ok.txt").string(), 2);
  REQUIRE(m.ok());
  REQUIRE(m->times.size() == 2);
  CHECK(m->times[0] == 0.0);
  CHECK(m->times[1] == Approx(1.0));
  REQUIRE(m->poses[0].size() == 2);
  CHECK(m->poses[0][0].bend_a == Approx(20 * std::numbers::pi / 180));
  CHECK(m->poses[0][1].twist2 == Approx(-std::numbers::pi / 2));
  std::ofstream(dir / "one.txt") << "5 1 1 1 1\n";
  auto one = io::read_motion_file((dir / "one.txt").string(), 1);
  REQUIRE(one.ok());
  CHECK(one->times.size() == 2);  // a single pose is held for a second
}
