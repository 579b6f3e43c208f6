// Where the sample poses come from, in the window (issue 26), driven by scripted input (app/gui/ui_script.h)
// under a virtual X server:
//   1. a clip-less humanoid (the VRM avatar dancer_vrm1.vrm) takes the built-in humanoid poses, reduces from
//      them, is posed with the puppet (a scripted drag), keyed twice and exported: the exported file exists
//      and passes the Khronos validator; the project saved after Reduce keeps the choice;
//   2. "another file..." (the file browser) gives the VRM avatar turned half a turn (dancer_vrm0.vrm) the
//   demo
//      dancer's clips, retargeted through the humanoid maps; the choice is undone and redone (Ctrl+Z in
//      Inspect); Reduce designs from those poses; the saved project names the file and reopens with it.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "io/gltf_validator_support.h"
#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool sources_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string sources_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs the window on `file` with `script` (written to dir/name.txt), in a private config and data folder;
// returns the exit status (0: every action and expect passed), the log in dir/name.log.
int run_sources_script(const fs::path& dir, const std::string& name, const fs::path& file,
                       const std::string& script) {
  const fs::path script_path = dir / (name + ".txt");
  std::ofstream(script_path) << script;
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " XDG_DATA_HOME=" + test::quote(dir / "data") +
                          " timeout 600 xvfb-run -a -s '-screen 0 1400x900x24' " +
                          test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
                          test::quote(script_path) + " > " + test::quote(dir / (name + ".log")) + " 2>&1";
  const int status = std::system(cmd.c_str());
  UNSCOPED_INFO(cmd << "\n" << sources_read(script_path) << "\n" << sources_read(dir / (name + ".log")));
  return status;
}

// Reduce without the error curve (faster), then wait for the plan.
const char* kReduce =
    "click Tangible/steps/Reduce\nwait 1\nclick \"also compute the error-vs-joints curve\"\n"
    "click Tangible/steps/Reduce/Reduce\nwait_job 300\nwait 2\nexpect plan.ready == true\n";

// The puppet's rotate handle with the most room around it on the 3D view (pixels to the nearest other
// handle in `room`), "" when none: what a scripted drag can grab without catching a neighbour.
std::string roomiest_rotate_handle(const nlohmann::json& points, double* room) {
  std::string best;
  *room = 0;
  for (auto it = points.begin(); it != points.end(); ++it) {
    const std::string& name = it.key();
    if (name == "root" || name.rfind("tip ", 0) == 0) continue;
    const double x = it.value()[0], y = it.value()[1];
    if (!(x > 440 && x < 1240 && y > 60 && y < 700)) continue;
    double nearest = std::numeric_limits<double>::infinity();
    for (auto other = points.begin(); other != points.end(); ++other)
      if (other.key() != name)
        nearest = std::min(nearest, std::hypot(double(other.value()[0]) - x, double(other.value()[1]) - y));
    if (nearest > *room) best = name, *room = nearest;
  }
  return best;
}

nlohmann::json sources_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

}  // namespace

TEST_CASE("window: a clip-less humanoid reduces from the built-in poses, is posed, keyed and exported",
          "[app][window][humanoid]") {
  if (!sources_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_sample_library");
  const fs::path vrm = dir / "avatar.vrm";
  fs::copy_file(test::source_dir() / "assets/dancer_vrm1.vrm", vrm);
  // Run 1: the library by default (Inspect says so), Reduce, save, the puppet's handles.
  std::string s = "timeout 400\nwait 3\nclick Tangible/steps/Inspect\nwait 2\n";
  s += "expect inspect.sample_poses_from == \"library\"\n";  // main: no such value (no choice in Inspect)
  s += "expect inspect.sample_poses_line contains \"sample poses from the built-in humanoid library\"\n";
  s += "expect inspect.sample_poses >= 40\n";
  s += "screenshot " + (dir / "inspect_library.png").string() + "\n";
  s += kReduce;
  s += "click \"Save project\"\nwait 1\nclick Pose\nwait 3\nexpect puppet.ready == true\n";
  s += "probe " + (dir / "handles.json").string() + "\n";
  REQUIRE(run_sources_script(dir, "reduce", vrm, s) == 0);
  const fs::path project = dir / "avatar.tangible.json";
  REQUIRE(fs::exists(project));
  const nlohmann::json saved = sources_json(project);
  REQUIRE(saved.is_object());
  CHECK(saved["sample_pose_source"]["kind"] == "library");
  const nlohmann::json handles = sources_json(dir / "handles.json");
  REQUIRE(handles.is_object());
  double room = 0;
  const std::string handle = roomiest_rotate_handle(handles["points"], &room);
  INFO("rotate handle " << handle << " (" << room << " px of room)");
  REQUIRE(!handle.empty());
  REQUIRE(room >= 10);

  // Run 2: the project reopens with the library, the puppet turns a bone, two keys, export.
  const fs::path out = dir / "posed.glb";
  s = "timeout 400\nwait 3\nclick Tangible/steps/Inspect\nwait 2\n";
  s += "expect inspect.sample_poses_from == \"library\"\nexpect plan.ready == true\n";
  s += "click Pose\nwait 3\nexpect puppet.ready == true\n";
  s += "save \"puppet.rotation." + handle + "\" as before\n";
  s += "drag \"@" + handle + "\" +34,-22 frames=8\nwait 2\n";
  s += "expect puppet.rotate_degrees > 3\nexpect \"puppet.rotation." + handle + "\" != $before\n";
  s += "screenshot " + (dir / "posed.png").string() + "\n";
  s += "key k\nwait 1\naction puppet.time 1\n";
  s += "drag \"@" + handle + "\" +-30,26 frames=6\nwait 1\nkey k\nwait 1\nexpect puppet.take_keys == 2\n";
  s += "action puppet.export " + out.string() + "\nwait 2\n";
  REQUIRE(run_sources_script(dir, "pose", project, s) == 0);
  REQUIRE(fs::exists(out));
  CHECK(fs::file_size(out) > 1000);
  test::check_gltf_validator_clean(out);
}

TEST_CASE("window: sample poses from another file (the file browser), undone, reduced, saved and reopened",
          "[app][window][humanoid]") {
  if (!sources_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_sample_file");
  const fs::path vrm = dir / "turned.vrm";
  const fs::path dancer = dir / "dancer.glb";
  fs::copy_file(test::source_dir() / "assets/dancer_vrm0.vrm", vrm);
  fs::copy_file(test::source_dir() / "assets/dancer.glb", dancer);
  // Run 1: another file... -> dancer.glb through the browser's path field; undo, redo; Reduce; save.
  std::string s = "timeout 400\nwait 3\nclick Tangible/steps/Inspect\nwait 2\n";
  s += "expect inspect.sample_poses_from == \"library\"\n";
  s += "click \"another file...\"\nwait 2\nclick \"##path\"\nkey ctrl+a\ntype \"" + dancer.string() +
       "\"\nkey enter\nwait 3\n";
  s += "expect inspect.sample_poses_from == \"file\"\n";
  s += "expect inspect.sample_poses_line contains \"24 sample poses from the clips of dancer.glb\"\n";
  // dancer_vrm0 is the dancer turned half a turn: by name its poses would mirror, so the humanoid maps.
  s += "expect inspect.sample_poses_line contains \"humanoid maps\"\nexpect inspect.sample_poses == 24\n";
  s += "screenshot " + (dir / "inspect_file.png").string() + "\n";
  s += "key ctrl+z\nwait 2\nexpect inspect.sample_poses_from == \"library\"\n";
  s += "expect inspect.sample_poses >= 40\n";
  s += "key ctrl+shift+z\nwait 2\nexpect inspect.sample_poses_from == \"file\"\nexpect inspect.sample_poses "
       "== 24\n";
  s += kReduce;
  s += "click \"Save project\"\nwait 1\n";
  REQUIRE(run_sources_script(dir, "choose", vrm, s) == 0);
  const fs::path project = dir / "turned.tangible.json";
  REQUIRE(fs::exists(project));
  const nlohmann::json saved = sources_json(project);
  REQUIRE(saved.is_object());
  CHECK(saved["sample_pose_source"]["kind"] == "file");
  CHECK(saved["sample_pose_source"]["path"] == "dancer.glb");  // beside the project: relative
  // The plan was designed from those 24 poses.
  const nlohmann::json plan = sources_json(dir / std::string(saved["plan"]));
  REQUIRE(plan.is_object());
  CHECK(plan["samples"].size() == 24);

  // Run 2: the project reopens with the other file's poses and its plan.
  s = "timeout 200\nwait 3\nclick Tangible/steps/Inspect\nwait 2\n";
  s += "expect inspect.sample_poses_from == \"file\"\nexpect inspect.sample_poses == 24\n";
  s += "expect inspect.sample_poses_file contains \"dancer.glb\"\nexpect plan.ready == true\n";
  REQUIRE(run_sources_script(dir, "reopen", project, s) == 0);
}
