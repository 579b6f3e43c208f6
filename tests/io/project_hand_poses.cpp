// The project's sample poses posed by hand (io/project_json.h "hand_poses", issue 26): invalid entries first,
// naming the element, then a round trip (the window's save and open).
#include <string>

#include "io/project_json.h"
#include "test_support.h"

using namespace tangible;

namespace {

std::string hand_project(const std::string& poses) {
  return R"({"format":"tangible-project","version":1,"character":"a.glb","hand_poses":)" + poses + "}";
}

}  // namespace

TEST_CASE("project hand_poses: malformed poses are refused, naming the pose and element", "[io][project]") {
  CHECK_THAT(io::parse_project(hand_project("{}"), "p.json").error(), Catch::Contains("p.json: hand_poses"));
  CHECK_THAT(io::parse_project(hand_project("[1]"), "p.json").error(), Catch::Contains("hand_poses[0]"));
  CHECK_THAT(
      io::parse_project(hand_project(R"([{"rotations":[[1,0,0,0]],"translations":[]}])"), "p.json").error(),
      Catch::Contains("1 rotations but 0 translations"));
  CHECK_THAT(
      io::parse_project(hand_project(R"([{"rotations":[[0,0,0,0]],"translations":[[0,0,0]]}])"), "p.json")
          .error(),
      Catch::Contains("hand_poses[0].rotations[0]"));
  CHECK_THAT(
      io::parse_project(hand_project(R"([{"rotations":[[1,0,0]],"translations":[[0,0,0]]}])"), "p.json")
          .error(),
      Catch::Contains("hand_poses[0].rotations[0]"));
  CHECK_THAT(
      io::parse_project(hand_project(R"([{"rotations":[[1,0,0,0]],"translations":[[0,"x",0]]}])"), "p.json")
          .error(),
      Catch::Contains("hand_poses[0].translations[0]"));
  // Absent or null: none.
  auto none = io::parse_project(hand_project("null"), "p.json");
  REQUIRE(none);
  CHECK(none->hand_poses.empty());
}

TEST_CASE("project hand_poses: a round trip keeps every rotation and translation", "[io][project]") {
  io::Project p;
  p.character = "a.glb";
  for (int k = 0; k < 2; ++k) {
    io::Project::HandPose h;
    for (int j = 0; j < 3; ++j) {
      h.rotations.push_back(
          Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * (j + 1) + k, Eigen::Vector3d(1, 2, 3).normalized())));
      h.translations.emplace_back(0.5 * j, -0.25 * k, 1.0 / 3.0);
    }
    p.hand_poses.push_back(h);
  }
  auto back = io::parse_project(io::project_to_json_text(p), "p.json");
  REQUIRE(back);
  REQUIRE(back->hand_poses.size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    REQUIRE(back->hand_poses[k].rotations.size() == 3);
    REQUIRE(back->hand_poses[k].translations.size() == 3);
    for (size_t j = 0; j < 3; ++j) {
      CHECK(back->hand_poses[k].rotations[j].angularDistance(p.hand_poses[k].rotations[j]) < 1e-12);
      CHECK((back->hand_poses[k].translations[j] - p.hand_poses[k].translations[j]).norm() < 1e-15);
    }
  }
  // A project without them writes no key (older readers see the file they know).
  io::Project plain;
  plain.character = "a.glb";
  CHECK(io::project_to_json_text(plain).find("hand_poses") == std::string::npos);
}
