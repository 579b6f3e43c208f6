// The mouse puppet in the window (issue 14), driven by the scripted input harness (app/gui/ui_script.h)
// under a virtual X server. Two runs of the executable: the first reduces the demo dragon through the UI
// and saves the project, then lists the puppet's handles (a probe); the test picks handles that stand
// apart on screen and writes the second script, which opens the project (no reduction) and drags: a rotate
// handle turns its bone; a pinned effector stays within 1e-3 of the bind diagonal while another reaches a
// point within 1% of it (on the filled pose); undo/redo restore the pose exactly; keys at two times play
// back interpolated; the take exports and passes the Khronos validator.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/gltf_validator_support.h"
#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool puppet_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

int run_window_script(const fs::path& dir, const fs::path& file, const fs::path& script,
                      const std::string& log) {
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " timeout 900 xvfb-run -a -s '-screen 0 1400x900x24' " +
                          test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
                          test::quote(script) + " > " + test::quote(dir / log) + " 2>&1";
  return std::system(cmd.c_str());
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

// Smallest screen distance from point `name` to every other published point (pixels).
double clearance(const nlohmann::json& points, const std::string& name) {
  const double x = points[name][0], y = points[name][1];
  double best = std::numeric_limits<double>::infinity();
  for (auto it = points.begin(); it != points.end(); ++it) {
    if (it.key() == name) continue;
    const double dx = double(it.value()[0]) - x, dy = double(it.value()[1]) - y;
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

bool on_view(const nlohmann::json& points, const std::string& name) {
  const double x = points[name][0], y = points[name][1];
  return x > 440 && x < 1240 && y > 60 && y < 700;
}

Eigen::Quaterniond quat_at(const nlohmann::json& pose, size_t j) {
  return Eigen::Quaterniond(pose[4 * j], pose[4 * j + 1], pose[4 * j + 2], pose[4 * j + 3]);
}

}  // namespace

TEST_CASE("window: the mouse puppet rotates, reaches with pins, undoes, keys and exports",
          "[app][window][puppet]") {
  if (!puppet_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_puppet");
  const fs::path dragon = dir / "dragon.glb";
  fs::copy_file(test::source_dir() / "assets/dragon.glb", dragon);

  // Run 1: reduce through the UI, save the project, list the handles.
  const fs::path script1 = dir / "reduce.txt";
  std::ofstream(script1) << "timeout 900\n"
                            "wait 2\n"
                            "click Reduce\n"
                            "wait 1\n"
                            "click \"also compute the error-vs-joints curve\"\n"  // not needed here: faster
                            "expect widget Tangible/steps/Reduce/Reduce enabled\n"
                            "click Tangible/steps/Reduce/Reduce\n"
                            "wait_job 800\n"
                            "expect plan.ready == true\n"
                            "click \"Save project\"\n"
                            "wait 1\n"
                            "click Pose\n"
                            "wait 3\n"
                            "expect puppet.ready == true\n"
                            "probe "
                         << (dir / "handles.json").string() << "\n";
  {
    const int status = run_window_script(dir, dragon, script1, "log1.txt");
    INFO(read_text(dir / "log1.txt"));
    REQUIRE(status == 0);
  }
  const fs::path project = dir / "dragon.tangible.json";
  REQUIRE(fs::exists(project));
  const nlohmann::json handles = read_json(dir / "handles.json");
  REQUIRE(handles.is_object());
  const nlohmann::json& points = handles["points"];
  const nlohmann::json& values = handles["values"];
  // Pick a rotate handle and two effectors that stand apart on screen: the reaching one with the longest
  // chain among those with room around them, the pinned one the roomiest of the others.
  struct Candidate {
    std::string name;
    double room = 0, chain = 0;
  };
  std::vector<Candidate> tips;
  std::string rotate;
  double rotate_room = 0;
  for (auto it = points.begin(); it != points.end(); ++it) {
    const std::string& name = it.key();
    if (name == "root" || !on_view(points, name)) continue;
    const double room = clearance(points, name);
    if (name.rfind("tip ", 0) == 0)
      tips.push_back({name, room, values.value("puppet.chain." + name.substr(4), 0.0)});
    else if (room > rotate_room)
      rotate = name, rotate_room = room;
  }
  std::sort(tips.begin(), tips.end(), [](const Candidate& x, const Candidate& y) {
    const bool xr = x.room >= 18, yr = y.room >= 18;
    if (xr != yr) return xr;
    if (x.chain != y.chain) return x.chain > y.chain;
    return x.room > y.room;
  });
  REQUIRE(tips.size() >= 2);
  const std::string reach = tips[0].name;
  const auto pin_it = std::max_element(
      tips.begin() + 1, tips.end(), [](const Candidate& x, const Candidate& y) { return x.room < y.room; });
  const std::string pin = pin_it->name;
  INFO("rotate " << rotate << " (" << rotate_room << " px), reach " << reach << ", pin " << pin);
  REQUIRE(!rotate.empty());
  REQUIRE(rotate_room >= 12);
  const std::string pin_name = pin.substr(4), reach_name = reach.substr(4);

  // Run 2: open the project (the plan comes with it) and pose.
  const fs::path out_glb = dir / "posed.glb";
  const fs::path script2 = dir / "pose.txt";
  std::ofstream(script2) << "timeout 600\n"
                            "wait 2\n"
                            "click Pose\n"
                            "wait 3\n"
                            "expect puppet.ready == true\n"
                            "expect timeline.driver == \"puppet\"\n"
                            "save puppet.pose as start\n"
                            "save \"puppet.rotation."
                         << rotate
                         << "\" as bone_before\n"
                            "drag \"@"
                         << rotate
                         << "\" +34,-22 frames=8\n"
                            "wait 2\n"
                            "expect puppet.rotate_degrees > 3\n"
                            "expect \"puppet.rotation."
                         << rotate
                         << "\" != $bone_before\n"
                            "save puppet.pose as rotated\n"
                            "key ctrl+z\n"
                            "wait 1\n"
                            "expect puppet.pose == $start\n"
                            "key ctrl+shift+z\n"
                            "wait 1\n"
                            "expect puppet.pose == $rotated\n"
                            "action puppet.pin \""
                         << pin_name
                         << "\"\n"
                            "expect puppet.pins == 1\n"
                            "drag \"@"
                         << reach
                         << "\" +14,-10 frames=12\n"
                            "wait 2\n"
                            "expect puppet.reach_error < 0.01\n"
                            "expect puppet.pin_error < 0.001\n"
                            "probe "
                         << (dir / "reached.json").string()
                         << "\n"
                            "screenshot "
                         << (dir / "reached.png").string()
                         << "\n"
                            "key k\n"
                            "wait 1\n"
                            "save puppet.rotations as key_a\n"
                            "action puppet.time 1\n"
                            "drag \"@"
                         << rotate
                         << "\" +-30,26 frames=6\n"
                            "wait 1\n"
                            "key k\n"
                            "wait 1\n"
                            "expect puppet.take_keys == 2\n"
                            "save puppet.rotations as key_b\n"
                            "action puppet.time 0.5\n"
                            "wait 1\n"
                            "probe "
                         << (dir / "middle.json").string()
                         << "\n"
                            "action puppet.export "
                         << out_glb.string() << "\n";
  {
    const int status = run_window_script(dir, project, script2, "log2.txt");
    INFO(read_text(script2));
    INFO(read_text(dir / "log2.txt"));
    REQUIRE(status == 0);
  }
  // Keys at 0 and 1 s; at 0.5 s the take plays every joint's rotation halfway (slerp), as glTF LINEAR does.
  const nlohmann::json middle = read_json(dir / "middle.json");
  REQUIRE(middle.is_object());
  const nlohmann::json& a = middle["saved"]["key_a"];
  const nlohmann::json& b = middle["saved"]["key_b"];
  const nlohmann::json& m = middle["values"]["puppet.rotations"];
  REQUIRE(a.size() == m.size());
  REQUIRE(b.size() == m.size());
  const size_t joints = m.size() / 4;  // w, x, y, z of every joint
  double largest_turn = 0, worst = 0;
  for (size_t j = 0; j < joints; ++j) {
    const Eigen::Quaterniond qa = quat_at(a, j), qb = quat_at(b, j);
    largest_turn = std::max(largest_turn, qa.angularDistance(qb));
    worst = std::max(worst, quat_at(m, j).angularDistance(qa.slerp(0.5, qb)));
  }
  CHECK(largest_turn > 0.02);  // the two keys differ
  CHECK(worst < 1e-6);
  const nlohmann::json reached = read_json(dir / "reached.json");
  CHECK(double(reached["values"]["puppet.reach_error"]) < 0.01);
  CHECK(double(reached["values"]["puppet.pin_error"]) < 0.001);

  REQUIRE(fs::exists(out_glb));
  test::check_gltf_validator_clean(out_glb);
}
