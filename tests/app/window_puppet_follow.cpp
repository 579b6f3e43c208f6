// Issue 27 in the window: the Pose tab's handles follow the mouse (app/gui/puppet_drag.cpp on the core's
// core/puppet/puppet_drag.h), driven by the scripted input harness (app/gui/ui_script.h) under a virtual X
// server. Each character is reduced on the command line (`tangible reduce`, a few seconds) and opened as a
// project with that plan; a first run lists the handles on screen (a probe), a second drags.
//   1. the demo horse's front hoof dragged far above its shoulder stops at its joint limit: the leg's bones
//      stay within their limit ranges (soft limits: at most a small excess) and the hoof's handle shows the
//      limit; the reach says it is out of reach;
//   2. the handle of a short bone (the demo dragon's wing_hand_L) stays within 10 px of the cursor at every
//      frame of a rotate drag across its joint (handle pixel by the core's puppet_project, recorded per
//      frame);
//   3. a reachable wing-tip target (up and towards the camera, within the dragon's own range of motion) is
//      reached within 1% of the bind diagonal at the end of one drag, the tip under the cursor.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool follow_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string follow_read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json follow_read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in, nullptr, false);
}

// Copies assets/<name>.glb into `dir`, reduces it with the default kit and writes a project naming both.
fs::path follow_project(const fs::path& dir, const std::string& name) {
  fs::copy_file(test::source_dir() / "assets" / (name + ".glb"), dir / (name + ".glb"));
  const std::string cmd = test::quote(test::tangible_exe()) + " reduce " +
                          test::quote(dir / (name + ".glb")) + " -o " +
                          test::quote(dir / (name + ".plan.json")) + " -q --threads 1 > " +
                          test::quote(dir / "reduce.txt") + " 2>&1";
  INFO(follow_read_text(dir / "reduce.txt"));
  REQUIRE(std::system(cmd.c_str()) == 0);
  const fs::path project = dir / (name + ".tangible.json");
  std::ofstream(project) << nlohmann::json{
      {"format", "tangible-project"},
      {"version", 1},
      {"character", name + ".glb"},
      {"plan",
       name + ".plan.json"}}.dump(2);
  return project;
}

// Runs the window on `file` with `script` (its lines); returns the probe `probe` wrote.
nlohmann::json follow_run(const fs::path& dir, const fs::path& file, const std::string& tag,
                          const std::string& script) {
  const fs::path path = dir / (tag + ".txt"), log = dir / (tag + ".log");
  std::ofstream(path) << "timeout 600\nwait 2\nclick Pose\nwait 3\nexpect puppet.ready == true\n"
                      << script << "probe " << (dir / (tag + ".json")).string() << "\n";
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " timeout 900 xvfb-run -a -s '-screen 0 1400x900x24' " +
                          test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
                          test::quote(path) + " > " + test::quote(log) + " 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(follow_read_text(path));
  INFO(follow_read_text(log));
  REQUIRE(status == 0);
  const nlohmann::json probe = follow_read_json(dir / (tag + ".json"));
  REQUIRE(probe.is_object());
  return probe;
}

// A published value (REQUIRE: a build that does not publish it fails here, not later on a missing key).
const nlohmann::json& follow_value(const nlohmann::json& probe, const std::string& name) {
  INFO("value " << name);
  REQUIRE(probe.contains("values"));
  REQUIRE(probe["values"].contains(name));
  return probe["values"][name];
}

std::string follow_px(double x, double y) {
  return std::to_string(static_cast<int>(std::lround(x))) + "," +
         std::to_string(static_cast<int>(std::lround(y)));
}

double follow_distance(const nlohmann::json& a, const nlohmann::json& b) {
  double s = 0;
  for (size_t k = 0; k < a.size(); ++k) s += (double(a[k]) - double(b[k])) * (double(a[k]) - double(b[k]));
  return std::sqrt(s);
}

// The effector whose name starts with the label of rotate handle `handle` ("J3 wing_hand_L" -> "J3 ...").
std::string follow_effector_of(const nlohmann::json& values, const std::string& handle) {
  const std::string label = handle.substr(0, handle.find(' ')) + " ";
  for (auto it = values.begin(); it != values.end(); ++it)
    if (it.key().rfind("puppet.chain." + label, 0) == 0)
      return it.key().substr(std::string("puppet.chain.").size());
  return "";
}

// The rotate handle whose name ends with " <bone>".
std::string follow_handle(const nlohmann::json& points, const std::string& bone) {
  for (auto it = points.begin(); it != points.end(); ++it) {
    const std::string& n = it.key();
    if (n.size() > bone.size() && n.compare(n.size() - bone.size() - 1, std::string::npos, " " + bone) == 0 &&
        n.rfind("tip ", 0) != 0)
      return n;
  }
  return "";
}

}  // namespace

TEST_CASE("window: a hoof dragged far above the shoulder stops at its joint limit, and its handle shows it",
          "[app][window][puppet]") {
  if (!follow_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_puppet_hoof");
  const fs::path project = follow_project(dir, "horse");
  const nlohmann::json listed = follow_run(dir, project, "list", "");
  const nlohmann::json& points = listed["points"];
  const std::string shoulder = follow_handle(points, "upper_arm_F_L");
  REQUIRE(!shoulder.empty());
  const std::string cannon = follow_handle(points, "cannon_F_L");  // the leg chain's last joint part
  REQUIRE(!cannon.empty());
  const std::string hoof = follow_effector_of(listed["values"], cannon);
  INFO("shoulder handle " << shoulder << ", hoof " << hoof);
  REQUIRE(!hoof.empty());
  REQUIRE(points.contains("tip " + hoof));
  CHECK(follow_value(listed, "puppet.limits") == true);
  CHECK(follow_value(listed, "puppet.limit_reached." + hoof) == false);  // at bind: inside
  // Far above the shoulder: 300 px over the upper arm's handle (the horse stands about 400 px tall).
  const double sx = points[shoulder][0], sy = points[shoulder][1];
  const nlohmann::json dragged = follow_run(
      dir, project, "drag", "drag \"@tip " + hoof + "\" " + follow_px(sx, sy - 300) + " frames=20\nwait 2\n");
  const nlohmann::json& v = dragged["values"];
  const double excess = follow_value(dragged, "puppet.limit_excess." + hoof);
  const double reach_error = follow_value(dragged, "puppet.reach_error");
  follow_value(dragged, "puppet.limit_reached." + hoof);
  follow_value(dragged, "puppet.reach_unreachable");
  INFO("limit excess " << excess << " rad, reach error " << reach_error << " of the diagonal, message "
                       << v["puppet.message"]);
  // It stops at the limit: the handle shows it, the bones stand within their range (the soft limits leave
  // less than 3 degrees), the target is out of reach and the status line says so.
  CHECK(v["puppet.limit_reached." + hoof] == true);
  CHECK(excess < 0.05);
  CHECK(reach_error > 0.05);
  CHECK(v["puppet.reach_unreachable"] == true);
  CHECK(std::string(v["puppet.message"]).find("out of reach: stopped at the nearest point") !=
        std::string::npos);
  // It stops near the shoulder's height (the range the horse's sample poses cover, rear-up among them), far
  // below the cursor: not swung up over the shoulder.
  const double hoof_y = dragged["points"]["tip " + hoof][1];
  const double shoulder_y = follow_value(listed, "puppet.joint_px." + shoulder)[1];
  INFO("hoof ends at y " << hoof_y << " px, the shoulder joint at " << shoulder_y << ", the cursor at "
                         << sy - 300);
  CHECK(hoof_y > shoulder_y - 50);
}

TEST_CASE("window: a short bone's handle stays within 10 px of the cursor during a rotate drag",
          "[app][window][puppet]") {
  if (!follow_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_puppet_short_bone");
  const fs::path project = follow_project(dir, "dragon");
  const nlohmann::json listed = follow_run(dir, project, "list", "");
  const std::string handle = follow_handle(listed["points"], "wing_hand_L");
  REQUIRE(!handle.empty());
  const nlohmann::json& h = listed["points"][handle];
  const nlohmann::json& joint = follow_value(listed, "puppet.joint_px." + handle);
  REQUIRE(joint.size() == 2);
  const double hx = h[0], hy = h[1], jx = joint[0], jy = joint[1];
  const double apart = std::hypot(hx - jx, hy - jy);  // on screen (the bone may point at the camera)
  INFO("handle " << handle << " at " << hx << "," << hy << ", joint " << jx << "," << jy << ", " << apart
                 << " px apart");
  // Two drags on the ball about the joint (radius at least 40 px, the handle's lever): out to 32 px from the
  // joint across the bone's screen direction, then over the joint to the opposite side. The old puppet's
  // handle stayed on the bone, a few pixels from its joint, 20-30 px behind the cursor. Each drag's trace
  // gives the cursor and the handle's pixel at every frame.
  const double ux = apart > 1 ? (hx - jx) / apart : 1.0, uy = apart > 1 ? (hy - jy) / apart : 0.0;
  const double ax = jx - 32 * uy, ay = jy + 32 * ux;  // perpendicular to the bone on screen
  const double bx = jx + 32 * uy, by = jy - 32 * ux;
  const std::string out = "drag \"@" + handle + "\" " + follow_px(ax, ay) + " frames=12\nwait 2\n";
  const nlohmann::json first = follow_run(dir, project, "out", out);
  const nlohmann::json dragged =
      follow_run(dir, project, "across",
                 out + "drag " + follow_px(ax, ay) + " " + follow_px(bx, by) + " frames=16\nwait 2\n");
  double worst = 0;
  size_t frames = 0;
  for (const nlohmann::json* probe : {&first, &dragged}) {
    const nlohmann::json& trace = follow_value(*probe, "puppet.rotate_trace");
    REQUIRE(trace.size() % 4 == 0);
    CHECK(trace.size() / 4 >= 12);
    frames += trace.size() / 4;
    // The trace is in view pixels (from the 3D view's corner): the distance needs no offset.
    for (size_t f = 0; f < trace.size() / 4; ++f)
      worst = std::max(worst, std::hypot(double(trace[4 * f]) - double(trace[4 * f + 2]),
                                         double(trace[4 * f + 1]) - double(trace[4 * f + 3])));
  }
  INFO("largest handle-cursor distance " << worst << " px over " << frames << " frames");
  CHECK(worst < 10);
  // The handle ended under the cursor, and the bone turned (the last drag swings it through the view).
  const nlohmann::json& end = dragged["points"][handle];
  CHECK(std::hypot(double(end[0]) - bx, double(end[1]) - by) < 10);
  CHECK(double(dragged["values"]["puppet.rotate_degrees"]) > 30);
}

TEST_CASE("window: a reachable wing-tip target is reached within 1% of the bind diagonal in one drag",
          "[app][window][puppet]") {
  if (!follow_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_puppet_wing_tip");
  const fs::path project = follow_project(dir, "dragon");
  const nlohmann::json listed = follow_run(dir, project, "list", "");
  const std::string hand = follow_handle(listed["points"], "wing_hand_L");
  REQUIRE(!hand.empty());
  const std::string tip = follow_effector_of(listed["values"], hand);
  REQUIRE(!tip.empty());
  // Up and in, about 230 px: the wing lifts and swings towards the camera (the tip's depth changes by about
  // 14% of the bind diagonal), with no joint at its limit (inside the range of the dragon's sample poses).
  // The old puppet kept the target at the depth the drag started from and stopped 20.6 px (2.9% of the
  // diagonal) short of it.
  const nlohmann::json& from = listed["points"]["tip " + tip];
  const double tx = double(from[0]) - 130, ty = double(from[1]) - 194;
  const nlohmann::json reached = follow_run(
      dir, project, "reach", "drag \"@tip " + tip + "\" " + follow_px(tx, ty) + " frames=12\nwait 2\n");
  const nlohmann::json& v = reached["values"];
  const double error =
      follow_distance(v["puppet.effector." + tip], v["puppet.reach_target"]) / double(v["puppet.diagonal"]);
  INFO("reach error " << error << " of the bind diagonal (panel: " << v["puppet.reach_error"] << ")");
  CHECK(v["puppet.reach_unreachable"] == false);
  CHECK(v["puppet.limit_reached." + tip] == false);
  CHECK(error < 0.01);
  // The tip is under the cursor where it ended.
  const nlohmann::json& end = reached["points"]["tip " + tip];
  CHECK(std::hypot(double(end[0]) - tx, double(end[1]) - ty) < 10);
}
