// Issue 15's scenario suite: the window driven by scripted input (app/gui/ui_script.h) under a virtual X
// server, one numbered scenario per bullet, each ending in an assertion (a published widget value, a widget's
// state, a pixel count on a screenshot, or a file on disk). Four runs of the executable in all (CI time):
//   run 1, the demo dragon (scenarios 1-11): reduce, names, progress, questions, save, layout, instructions,
//          booklet, Help;
//   run 2, the project saved by run 1, at --ui-scale 2 (scenarios 12-14): plan, curve and time back; the
//          TrueType font at twice the size; a corpus bad file opened on top fails without an "opened" status;
//   run 3, the corpus Fox (scenarios 15-17): names, layout, Open with an unsaved plan, save beside the file;
//   run 4, the project saved by run 1 at 1280x800, its Live tab (scenarios 18-23): Record take says why it
//          is greyed out, the parts table names bound parts beside their ids, the counters explain
//          themselves, the tab's layout with the parts table, the virtual device's part box, and another
//          character (the corpus Fox) resetting the tab.
// Bullets asserted by unit tests instead (tests/app/window_state.cpp), because one run cannot see them: the
// progress never moving back and the complete device's error (a sequence of frames, not one value), and the
// booklet captions' font (a rendered glyph's anti-aliasing against the pixel font).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "record_support.h"
#include "render/image_io.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool scenario_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string scenario_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs `file` with `script` (written to dir/name.txt) in a private config and data folder; returns the
// exit status, the log in dir/name.log.
int run_scenarios(const fs::path& dir, const std::string& name, const fs::path& file,
                  const std::string& script, const std::string& extra = "",
                  const std::string& screen = "1400x900") {
  const fs::path script_path = dir / (name + ".txt");
  std::ofstream(script_path) << script;
  const std::string cmd =
      "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
      " XDG_DATA_HOME=" + test::quote(dir / "data") + " timeout 300 xvfb-run -a -s '-screen 0 " + screen +
      "x24' " + test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
      test::quote(script_path) + " " + extra + " > " + test::quote(dir / (name + ".log")) + " 2>&1";
  const int status = std::system(cmd.c_str());
  UNSCOPED_INFO(cmd << "\n" << scenario_read(dir / (name + ".log")));
  return status;
}

// Pixels within `tol` (per channel) of `rgb` in the rectangle [x0, x1) x [y0, y1).
int count_colour(const render::Image& im, int x0, int y0, int x1, int y1, int r, int g, int b, int tol) {
  int n = 0;
  for (int y = std::max(y0, 0); y < std::min(y1, im.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, im.width); ++x) {
      const uint8_t* p = &im.rgba[4 * (static_cast<size_t>(y) * im.width + x)];
      n += std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
    }
  return n;
}

int distinct_colours(const render::Image& im, int x0, int y0, int x1, int y1) {
  std::set<uint32_t> seen;
  for (int y = std::max(y0, 0); y < std::min(y1, im.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, im.width); ++x) {
      const uint8_t* p = &im.rgba[4 * (static_cast<size_t>(y) * im.width + x)];
      seen.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  return static_cast<int>(seen.size());
}

// `expect layout.overflow_px <= 1` on each of the side panel's tabs (the Live tab with a device connected:
// scenario 21). Instructions last: the scenarios after the check go on there.
std::string layout_checks() {
  std::string s;
  for (const char* tab : {"Inspect", "Kit", "Reduce", "Live", "Instructions"})
    s += std::string("click Tangible/steps/") + tab + "\nwait 3\nexpect layout.overflow_px <= 1\n";
  return s;
}

// Run 4's script (scenarios 18-23): the Live tab of the dragon's `project`, then the project opened again and
// `fox` opened on top. Writes probes (dir/live_blocked.json, dir/live_bound.json) and screenshots.
std::string live_tab_script(const fs::path& dir, const std::string& project, const fs::path& fox) {
  const std::string dot = " \xC2\xB7 ";  // the middle dot of "J1 · neck3"
  std::string d = "timeout 150\nwait 3\nclick Tangible/steps/Live\nwait 3\n";
  // 18. Record take is never greyed out silently: no source, then a device that has not bound yet.
  d += "expect widget \"Record take\" disabled\nexpect widget \"Key (K)\" disabled\n";
  d += "expect live.record_why == \"Connect or start the simulator\"\n";
  d += "screenshot " + (dir / "live_blocked.png").string() + "\n";
  d += "probe " + (dir / "live_blocked.json").string() + "\n";  // where the Key button is
  d += "click \"Start the built-in simulator\"\n";
  d += "expect live.record_why == \"Device not bound yet\"\n";  // the frame of the click: no sample yet
  d += "wait_until live.bound == true seconds=30\nwait 10\n";
  d += "expect widget \"Record take\" enabled\n";
  // 19. Bound parts: the plan's name beside the raw id (every row: the C++ checks below read the probe).
  d += "expect live.parts contains \"J1" + dot + "\"\nexpect live.parts contains \"S1" + dot + "\"\n";
  d += "probe " + (dir / "live_bound.json").string() + "\n";
  // 20. The counters explain themselves: lost/crc and data/s (table headers), the link's percentage and
  //     the fill's error (texts: moved to by the points the panel publishes).
  d += "hover Tangible/steps/Live/parts/lost\\/crc\nwait 2\n";
  d += "expect live.tooltip contains \"crc: damaged frames\"\nexpect live.tooltip contains \"Good:\"\n";
  d += "screenshot " + (dir / "live_tooltip.png").string() + "\n";
  d += "hover Tangible/steps/Live/parts/data\\/s\nwait 2\nexpect live.tooltip contains \"Good: 50\"\n";
  d += "move @live.link\nwait 2\nexpect live.tooltip contains \"Good: above 99%\"\n";
  // The simulator's clean link loses nothing, though the window steps only the newest state each frame.
  d += "expect live.link_received >= 99\nexpect live.link_lost == 0\n";
  // Issue 28: no gap warning on a clean simulated link (the decoder's device gaps, not the window's frame
  // stalls), and Calibrate is unavailable with the simulator, saying why (a zero taken from its moving
  // sample poses would bend every pose after it).
  d += "expect live.device_gaps == 0\nexpect live.samples_lost == 0\n";
  d += "expect widget \"Calibrate\" disabled\nexpect live.calibrate_enabled == false\n";
  d += "expect live.calibrate_why contains \"simulator\"\n";
  d += "move @live.fill\nwait 2\nexpect live.tooltip contains \"under 1% is good\"\n";
  d += "move 900,400\nwait 2\n";
  // 21. No label cut off on the Live tab with the parts table (its headers included) at 1280x800.
  d += "expect layout.overflow_px <= 1\n";
  d += "screenshot " + (dir / "live_simulator.png").string() + "\n";
  // 22. The virtual device's part box starts on the first joint part, with its sliders.
  d += "click Disconnect\nwait 2\nclick \"Virtual device\"\nwait 2\n";
  d += "expect live.source == \"virtual\"\nexpect live.part_box contains \"J1" + dot + "\"\n";
  d += "expect widget \"twist 1\" exists\nexpect widget \"Record take\" enabled\n";
  d += "expect layout.overflow_px <= 1\n";
  // 23. Opening resets the tab to the opened character: the same project again (the source, the export
  //     path typed), then another character (the message too; Record take says "Reduce first").
  const std::string open = "key ctrl+o\nwait 3\nclick \"##path\"\nkey ctrl+a\ntype \"";
  const std::string discard =
      "\"\nkey enter\nwait 3\nexpect window.question contains \"recorded take\"\nclick Discard\nwait 5\n"
      "click Tangible/steps/Live\nwait 3\n";
  d += "click \"Key (K)\"\nwait 2\nexpect live.message contains \"key at\"\n";
  d += "click \"export to\"\nkey ctrl+a\ntype \"" + (dir / "mine.glb").string() + "\"\nkey enter\nwait 2\n";
  d += "expect live.export_path == \"" + (dir / "mine.glb").string() + "\"\n";
  d += open + project + discard;
  // Discard forgets the key take: its journal goes too, so reopening recovers nothing.
  d += "expect plan.ready == true\nexpect live.source == \"none\"\nexpect live.message == \"\"\n";
  d += "expect live.export_path == \"" + (fs::path(project).parent_path() / "dragon-takes.glb").string() +
       "\"\n";
  d += "expect live.record_why == \"Connect or start the simulator\"\n";
  d += "click \"Virtual device\"\nwait 2\nclick \"Key (K)\"\nwait 2\nexpect live.message contains \"key "
       "at\"\n";
  d += open + fox.string() + discard;
  d += "expect live.source == \"none\"\nexpect live.message == \"\"\n";
  d += "expect live.export_path == \"" + (fs::weakly_canonical(dir) / "Fox-takes.glb").string() + "\"\n";
  d += "expect widget \"Record take\" disabled\nexpect live.record_why == \"Reduce first\"\n";
  d += "expect layout.overflow_px <= 1\n";
  d += "screenshot " + (dir / "live_fox.png").string() + "\n";
  return d;
}

}  // namespace

TEST_CASE("window scenarios: the demo dragon, then its project at UI scale 2", "[app][window][scenarios]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!scenario_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_scenarios_dragon");
  const fs::path data = fs::weakly_canonical(dir) / "data";
  const fs::path dragon = test::source_dir() / "assets/dragon.glb";
  const fs::path assets = test::source_dir() / "assets";
  std::set<std::string> assets_before;
  for (const auto& e : fs::directory_iterator(assets)) assets_before.insert(e.path().filename().string());
  const std::string project = (data / "tangible/dragon/dragon.tangible.json").string();

  std::string a = "timeout 200\n";
  // 1. Reduce: the progress names its phase while it runs (then 2: the parts are named as the plan does).
  a += "click Tangible/steps/Reduce\nclick Tangible/steps/Reduce/Reduce\nwait 2\n";
  a += "expect reduce.progress_phase exists\n";
  a += "wait_job 150\nwait 2\n";
  a += "expect reduce.parts contains \"J1 \xC2\xB7 \"\n";
  a += "expect reduce.parts contains \"S1 \xC2\xB7 \"\n";
  // 3. Quit with an unsaved plan asks first; Cancel keeps everything.
  a += "key ctrl+q\nwait 2\nexpect window.asking == true\nexpect window.question contains \"Quit: the device "
       "plan\"\n";
  a += "click Cancel\nwait 2\nexpect window.asking == false\nexpect plan.ready == true\n";
  // 4. New asks too.
  a += "key ctrl+n\nwait 2\nexpect window.question contains \"Start a new project\"\nclick Cancel\nwait 2\n";
  a += "expect window.has_character == true\n";
  // 5. Save confirms next to the button, and (6) the demo's project goes to the per-user folder.
  a += "click \"Save project\"\nwait 2\n";
  a += "expect reduce.save_feedback contains \"Saved to " + project + "\"\n";
  // 7. No label is cut off at 1280x800 on any tab.
  a += layout_checks();
  // 8. Instructions: the step is named as the plan does and its part and outlet fill the view.
  a += "expect instructions.current contains \" \xC2\xB7 \"\nexpect instructions.focus_fill > 0.35\n";
  a += "screenshot " + (dir / "instructions.png").string() + "\n";
  a += "click \"Next >\"\nwait 2\nexpect instructions.step == 2\nexpect instructions.focus_fill > 0.35\n";
  // 9. Show on character frames the whole device.
  a += "click \"Show on character\"\nwait 3\nexpect instructions.device_in_view == true\n";
  a += "click \"Show on character\"\nwait 2\n";
  // 10. The booklet goes to the per-user folder too.
  a += "click \"Export booklet\"\nwait 2\n";
  a += "expect instructions.status contains \"Wrote " +
       (data / "tangible/dragon/dragon-instructions").string() + "\"\n";
  // 11. Help: keyboard shortcuts, user guide, version.
  a += "click Help\nwait 1\nclick \"Keyboard shortcuts\"\nwait 2\nexpect window.help_shortcuts == true\n";
  a += "screenshot " + (dir / "help.png").string() + "\n";
  a += "click Help\nwait 1\nclick \"About Tangible\"\nwait 2\nexpect window.help_about == true\n";
  // Saved: New now closes at once.
  a += "key ctrl+n\nwait 2\nexpect window.asking == false\nexpect window.has_character == false\n";
  CHECK(run_scenarios(dir, "dragon", dragon, a) == 0);
  // 6. On disk: the project and plan in the per-user folder, nothing new among the program's assets.
  CHECK(fs::exists(project));
  CHECK(fs::exists(data / "tangible/dragon/dragon.plan.json"));
  CHECK(fs::exists(data / "tangible/dragon/dragon-instructions/step-01.png"));
  std::set<std::string> assets_after;
  for (const auto& e : fs::directory_iterator(assets)) assets_after.insert(e.path().filename().string());
  CHECK(assets_after == assets_before);
  // 8. The current step stands out: an orange band in the step list (side panel).
  auto shot = render::read_png((dir / "instructions.png").string());
  REQUIRE(shot.ok());
  CHECK(count_colour(*shot, 0, 0, 380, 800, 217, 115, 26, 12) > 2000);

  // Run 2: the saved project at UI scale 2 (a HiDPI screen), and a bad file opened on top.
  const fs::path bad = test::corpus_dir() / "bad-inputs/assimp_wrongTypes/badArray.gltf";
  std::string b = "timeout 120\nwait 3\n";
  // 12. The reopened project shows its plan, its error curve and the real reduction time.
  b += "click Tangible/steps/Reduce\nwait 3\nexpect plan.ready == true\nexpect reduce.seconds > 0.05\n";
  b += "expect reduce.curve_points >= 2\n";
  // 13. Type at twice the size: 30-pixel TrueType glyphs.
  b += "expect window.ui_scale == 2\nexpect window.font_pixels == 30\n";
  b += "screenshot " + (dir / "scale2.png").string() + "\n";
  // 14. A failed open leaves no "opened X" status.
  b += "key ctrl+o\nwait 3\nclick \"##path\"\nkey ctrl+a\ntype \"" + bad.string() + "\"\nkey enter\nwait 3\n";
  b += "expect status_line contains \"could not open badArray.gltf\"\nexpect load_error != \"\"\n";
  b += "expect window.has_character == true\n";
  CHECK(run_scenarios(dir, "project", project, b, "--ui-scale 2", "2600x1700") == 0);
  auto big = render::read_png((dir / "scale2.png").string());
  REQUIRE(big.ok());
  CHECK(big->width == 2560);
  CHECK(big->height == 1600);
  // Anti-aliased glyphs in the menu bar: many grey levels (the built-in pixel font has two).
  CHECK(distinct_colours(*big, 0, 0, 700, 40) > 20);

  // Run 4: the saved project at the default size, its Live tab; then another character.
  const fs::path fox = fs::weakly_canonical(dir) / "Fox.glb";  // a folder of the user's, writable
  fs::copy_file(test::corpus_dir() / "KhronosFox/Fox.glb", fox, fs::copy_options::overwrite_existing);
  const std::string d = live_tab_script(dir, project, fox);
  CHECK(run_scenarios(dir, "live", project, d) == 0);
  // 19. Every row of the bound device: "<plan name> (<8 hex digits>)", in the plan's naming.
  std::ifstream probe_in(dir / "live_bound.json");
  REQUIRE(probe_in);
  const nlohmann::json probe = nlohmann::json::parse(probe_in, nullptr, false);
  REQUIRE(probe.is_object());
  REQUIRE(probe["values"]["live.parts"].is_string());
  std::stringstream rows(probe["values"]["live.parts"].get<std::string>());
  const std::regex named("[JS][0-9]+ \xC2\xB7 .+ \\([0-9a-f]{8}\\)");
  int row_count = 0;
  for (std::string row; std::getline(rows, row); ++row_count) CHECK(std::regex_match(row, named));
  CHECK(row_count == probe["values"]["plan.parts"].get<double>());
  // 18. The reason is on screen: grey text on the Key button's row, right of it (TextDisabled, 128 grey).
  std::ifstream blocked_in(dir / "live_blocked.json");
  REQUIRE(blocked_in);
  const nlohmann::json blocked = nlohmann::json::parse(blocked_in, nullptr, false);
  REQUIRE(blocked.is_object());
  const nlohmann::json& key = blocked["widgets"]["Key (K)"];
  REQUIRE(key.is_object());
  auto blocked_shot = render::read_png((dir / "live_blocked.png").string());
  REQUIRE(blocked_shot.ok());
  const int kx = static_cast<int>(key["x"].get<double>() + key["w"].get<double>()) + 4;
  const int ky = static_cast<int>(key["y"].get<double>());
  CHECK(count_colour(*blocked_shot, kx, ky, 380, ky + static_cast<int>(key["h"].get<double>()), 128, 128, 128,
                     40) > 40);
  // 20. The tooltip is on screen: a box of the tooltip's background right of the side panel.
  auto tip = render::read_png((dir / "live_tooltip.png").string());
  REQUIRE(tip.ok());
  CHECK(count_colour(*tip, 380, 0, 1280, 400, 20, 20, 20, 10) > 5000);
}

TEST_CASE("window scenarios: the corpus Fox", "[app][window][scenarios][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!scenario_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_scenarios_fox");
  const fs::path fox = fs::weakly_canonical(dir) / "Fox.glb";  // a folder of the user's, writable
  fs::copy_file(test::corpus_dir() / "KhronosFox/Fox.glb", fox);
  std::string c = "timeout 200\n";
  // 15. Parts named as the plan does on another character.
  c += "click Tangible/steps/Reduce\nclick Tangible/steps/Reduce/Reduce\nwait_job 150\nwait 2\n";
  c += "expect reduce.parts contains \"J1 \xC2\xB7 \"\n";
  // 16. Layout at 1280x800 with the Fox's clip names.
  c += layout_checks();
  // 17. Open with an unsaved plan asks; Save then goes beside the user's file.
  c += "click File\nwait 1\nclick \"Open demo dragon\"\nwait 2\n";
  c += "expect window.question contains \"Open another file: the device plan\"\nclick Cancel\nwait 2\n";
  c += "click Tangible/steps/Reduce\nwait 2\nclick \"Save project\"\nwait 2\n";
  c += "expect reduce.save_feedback contains \"Saved to " +
       (fs::weakly_canonical(dir) / "Fox.tangible.json").string() + "\"\n";
  CHECK(run_scenarios(dir, "fox", fox, c) == 0);
  CHECK(fs::exists(fs::weakly_canonical(dir) / "Fox.tangible.json"));
  CHECK(fs::exists(fs::weakly_canonical(dir) / "Fox.plan.json"));
}

// Issue 26: a VRM avatar has no clips; the window gives it the built-in humanoid library as sample poses (and
// says so in the status line), so Reduce designs its device. Before, Reduce had no sample poses to span.
TEST_CASE("window scenarios: a clip-less VRM avatar reduces from the built-in humanoid library", "[app][window]") {
  if (!scenario_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_vrm_library");
  const fs::path vrm = test::source_dir() / "assets/dancer_vrm1.vrm";
  std::string s = "timeout 150\nwait 3\n";
  s += "expect window.status_line contains \"built-in humanoid library\"\n";
  s += "click Tangible/steps/Reduce\nclick Tangible/steps/Reduce/Reduce\nwait_job 120\nwait 2\n";
  s += "expect plan.ready == true\n";  // before: the status line had no such word and Reduce no sample poses
  CHECK(run_scenarios(dir, "vrm_library", vrm, s) == 0);
}
