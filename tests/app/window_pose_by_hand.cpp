// Issue 26 item 4 in the window, "pose by hand, then design": a non-humanoid without clips (the demo dragon
// with its animations stripped) opens with every deforming bone a handle in the Pose tab (no plan yet);
// three poses made by hand and added as sample poses let Reduce design a device; the poses are one undo
// step each and are saved in the project, so opening it again brings them (and the plan made from them).
// Three runs of the window under a virtual X server: list the handles; pose, add x3, undo/redo, Reduce,
// save; open the project.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "app/gui/unsaved_work.h"
#include "io/gltf_builder.h"
#include "io/gltf_document.h"
#include "io/gltf_write.h"
#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool by_hand_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string by_hand_read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs the window on `file` with the script `lines`; returns the probe written at its end.
nlohmann::json by_hand_run(const fs::path& dir, const fs::path& file, const std::string& tag,
                           const std::string& lines) {
  const fs::path script = dir / (tag + ".txt"), log = dir / (tag + ".log"), probe = dir / (tag + ".json");
  std::ofstream(script) << "timeout 900\nwait 2\n" << lines << "probe " << probe.string() << "\n";
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " timeout 900 xvfb-run -a -s '-screen 0 1400x900x24' " +
                          test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
                          test::quote(script) + " > " + test::quote(log) + " 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(by_hand_read_text(script));
  INFO(by_hand_read_text(log));
  REQUIRE(status == 0);
  std::ifstream in(probe);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  REQUIRE(j.is_object());
  return j;
}

// The rotate handle whose name ends with " <bone>".
std::string by_hand_handle(const nlohmann::json& points, const std::string& bone) {
  for (auto it = points.begin(); it != points.end(); ++it) {
    const std::string& n = it.key();
    if (n.rfind("tip ", 0) != 0 && n.size() > bone.size() &&
        n.compare(n.size() - bone.size() - 1, std::string::npos, " " + bone) == 0)
      return n;
  }
  return "";
}

}  // namespace

TEST_CASE(
    "window: a non-humanoid without clips is posed by hand, three sample poses added, and Reduce designs "
    "its device",
    "[app][window][puppet][humanoid]") {
  if (!by_hand_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_pose_by_hand");
  const fs::path dragon = dir / "dragon-no-clips.glb";
  {
    auto doc = io::load_gltf_document((test::source_dir() / "assets/dragon.glb").string());
    REQUIRE(doc);
    auto built = io::gltf_builder_from_document(*doc);
    REQUIRE(built);
    built->doc.erase("animations");
    REQUIRE(io::write_gltf(*built, dragon.string()));
  }

  // Run 1: no plan, yet a puppet over the whole skeleton; Reduce has nothing to work from and says where to
  // go.
  const nlohmann::json listed = by_hand_run(dir, dragon, "list",
                                            "click Pose\nwait 3\n"
                                            "expect puppet.ready == true\n"
                                            "expect puppet.by_hand == true\n"
                                            "expect plan.ready == false\n");
  const nlohmann::json& values = listed["values"];
  CHECK(double(values["puppet.handles"]) > 60);  // the dragon's deforming bones with a child
  CHECK(double(values["puppet.effectors"]) >= 6);
  const std::string wing = by_hand_handle(listed["points"], "wing_upper_L");
  const std::string neck = by_hand_handle(listed["points"], "neck3");
  const std::string tail = by_hand_handle(listed["points"], "tail4");
  INFO("handles " << wing << ", " << neck << ", " << tail);
  REQUIRE(!wing.empty());
  REQUIRE(!neck.empty());
  REQUIRE(!tail.empty());

  // Run 2: three poses by hand, each added; a fourth added and undone (redo brings it back, undo again);
  // Reduce (from these three alone) designs a device; save the project.
  const std::string pose =
      std::string("click Pose\nwait 3\nexpect puppet.ready == true\n") + "drag \"@" + wing +
      "\" +60,-50 frames=8\nwait 1\n" + "save puppet.pose as p1\naction puppet.add_sample\n" +
      "expect puppet.sample_poses_by_hand == 1\n" + "drag \"@" + neck + "\" +-50,-40 frames=8\nwait 1\n" +
      "expect puppet.pose != $p1\nsave puppet.pose as p2\n" + "click \"Add as sample pose\"\nwait 1\n" +
      "expect puppet.sample_poses_by_hand == 2\n" + "drag \"@" + tail + "\" +50,45 frames=8\nwait 1\n" +
      "expect puppet.pose != $p2\n" + "action puppet.add_sample\nexpect puppet.sample_poses_by_hand == 3\n" +
      "action puppet.add_sample\nexpect puppet.sample_poses_by_hand == 4\n" +
      "key ctrl+z\nwait 1\nexpect puppet.sample_poses_by_hand == 3\n" +
      "key ctrl+shift+z\nwait 1\nexpect puppet.sample_poses_by_hand == 4\n" +
      "key ctrl+z\nwait 1\nexpect puppet.sample_poses_by_hand == 3\n" +
      "click Reduce\nwait 1\n"
      "expect reduce.hand_poses == 3\n"
      "expect reduce.sample_poses == 3\n"
      "click \"also compute the error-vs-joints curve\"\n"
      "click Tangible/steps/Reduce/Reduce\n"
      "wait_job 600\n"
      "expect plan.ready == true\n"
      "click \"Save project\"\nwait 1\n"
      "click Pose\nwait 3\n"
      "expect puppet.ready == true\n"
      "expect puppet.by_hand == false\n";
  const nlohmann::json designed = by_hand_run(dir, dragon, "pose", pose);
  CHECK(double(designed["values"]["puppet.handles"]) >= 2);  // the device's joints now
  CHECK(double(designed["values"]["puppet.handles"]) < double(values["puppet.handles"]));
  const fs::path project = dir / "dragon-no-clips.tangible.json";
  REQUIRE(fs::exists(project));
  {
    std::ifstream in(project);
    const nlohmann::json p = nlohmann::json::parse(in, nullptr, false);
    REQUIRE(p.is_object());
    REQUIRE(p["hand_poses"].size() == 3);
    CHECK(p["hand_poses"][0]["rotations"].size() == p["hand_poses"][0]["translations"].size());
    CHECK(!std::string(p["plan"]).empty());
  }

  // Run 3: the project brings the three poses and the plan made from them.
  by_hand_run(dir, project, "reopen",
              "expect plan.ready == true\n"
              "click Reduce\nwait 1\n"
              "expect reduce.hand_poses == 3\n"
              "click Pose\nwait 3\n"
              "expect puppet.ready == true\n"
              "expect puppet.sample_poses_by_hand == 3\n");
}

TEST_CASE("unsaved work: sample poses posed by hand are named, and Save project keeps them",
          "[app][model][puppet]") {
  app::UnsavedWork w;
  CHECK_FALSE(w.any());
  w.sample_poses = true;
  CHECK(w.any());
  CHECK(w.project());
  CHECK(w.describe() == "the sample poses posed by hand");
  w.plan = true;
  w.takes = 2;
  CHECK(w.describe() == "the device plan, the sample poses posed by hand and 2 recorded takes");
  w.sample_poses = false;
  w.mapping = true;
  CHECK(w.describe() == "the device plan, the blend-shape mapping and 2 recorded takes");
}
