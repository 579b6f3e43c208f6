// Issue 29, the window's second round: one short window scenario per item (scripted input,
// app/gui/ui_script.h, under a virtual X server), as a new user met them. What each one did on main before
// (0add108, run with main's binary) is named at each test. Item 1's CPU figures are measured by
// tests/bench/window_cpu.sh, not here; its test below only counts the frames an idle window draws.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool issue29_have(const char* tool) {
  return std::system(("command -v " + std::string(tool) + " > /dev/null 2>&1").c_str()) == 0;
}

std::string issue29_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// One test's folder: a project of the dragon with the shipped plan (proj/dragon.tangible.json), so that the
// Live tab has a plan without reducing.
struct Issue29Setup {
  fs::path dir, project;
  explicit Issue29Setup(const std::string& name) {
    dir = fs::weakly_canonical(test::scratch_dir("window_issue29_" + name));
    fs::create_directories(dir / "proj/plans");
    fs::copy_file(test::source_dir() / "assets/dragon.glb", dir / "proj/dragon.glb");
    fs::copy_file(test::source_dir() / "assets/plans/dragon-diy.plan.json",
                  dir / "proj/plans/dragon.plan.json");
    project = dir / "proj/dragon.tangible.json";
    std::ofstream(project) << "{\"format\":\"tangible-project\",\"version\":1,\"character\":\"dragon.glb\","
                              "\"plan\":\"plans/dragon.plan.json\"}\n";
  }

  // The window command on `file` with the script `body` (after a settling wait); environment(config) goes
  // before it.
  std::string command(const std::string& name, const fs::path& file, const std::string& body,
                      const std::string& extra = "") {
    const fs::path script = dir / (name + ".txt");
    std::ofstream(script) << "timeout 250\nwait 3\n" << body << "\n";
    return test::quote(test::tangible_exe()) + " " + (file.empty() ? "" : test::quote(file)) + " --script " +
           test::quote(script) + " " + extra;
  }
  // `config` names the config folder (recent files, the Open dialog's last folder), shared by runs that
  // continue one another.
  std::string environment(const std::string& config) const {
    return "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / ("config-" + config)) +
           " XDG_DATA_HOME=" + test::quote(dir / "data");
  }
  int run(const std::string& name, const fs::path& file, const std::string& config, const std::string& body,
          const std::string& extra = "", const std::string& screen = "1400x900x24") {
    const std::string cmd = environment(config) + " timeout 300 xvfb-run -a -s '-screen 0 " + screen + "' " +
                            command(name, file, body, extra) + " > " +
                            test::quote(dir / (name + ".log")) + " 2>&1";
    const int status = std::system(cmd.c_str());
    UNSCOPED_INFO(cmd << "\n"
                      << issue29_read(dir / (name + ".txt")) << "\n"
                      << issue29_read(dir / (name + ".log")));
    return status;
  }
};

// The Live tab through its states with one take: simulator connected, the take recorded, exported,
// disconnected, connected again; the take's Play fully inside the panel in each (no scrolling), and the
// message shown after the export. The Instructions' booklet export first, whose "Wrote ..." the status line
// must not keep.
std::string issue29_live_states() {
  const std::string play = "expect widget \"Play##take\" visible\n";
  return "click Tangible/steps/Instructions\nwait 3\nclick \"Export booklet\"\nwait 3\n"
         "expect status_line contains \"Wrote\"\n"
         "click Tangible/steps/Live\nwait 3\n"
         "click \"Start the built-in simulator\"\nwait_until live.bound == true seconds=30\nwait 5\n"
         "click \"Record take\"\nwait 40\nclick Stop\nwait 5\n" +
         play + "click \"Key (K)\"\nwait 3\nexpect status_line contains \"key at\"\n" + play +
         "click \"Export takes as glTF\"\nwait 5\n" + play +
         "expect status_line contains \"exported 2 take(s)\"\nexpect live.message_outside_px <= 0.5\n"
         "click Disconnect\nwait 5\n" +
         play + "click \"Start the built-in simulator\"\nwait_until live.bound == true seconds=30\nwait 5\n" +
         play + "expect layout.overflow_px <= 0\n";
}

}  // namespace

// Item 1. An idle window (the clip paused, nothing moving) waits for events: in 6 s it draws a few frames
// (twice a second at most, plus a few after the last input), where a window drawing continuously draws one
// per frame time. With the clip playing it keeps drawing. Main: no `idle` step (its window draws
// continuously: 0.30-0.38 cores paused, tests/bench/window_cpu.sh).
TEST_CASE("window: issue 29 item 1: a paused window waits for events instead of drawing",
          "[app][window][issue29]") {
  if (!issue29_have("xvfb-run")) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue29Setup t("idle");
  const std::string body =
      "idle 6\nexpect idle.frames >= 12\nclick timeline/Pause\nwait 3\n"
      "idle 6\nexpect idle.frames <= 30\n";
  REQUIRE(t.run("idle", test::source_dir() / "assets/dragon.glb", "idle", body) == 0);
}

// Item 2 at 1280x800. Main: the take's Play is right of the gap line, cut at the panel's edge (its rectangle
// at x 360-400 of a 380-wide panel), and the status line keeps "Wrote ..." after the key.
TEST_CASE("window: issue 29 item 2: the take's Play is visible in every Live-tab state (1280x800)",
          "[app][window][issue29]") {
  if (!issue29_have("xvfb-run")) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue29Setup t("live");
  REQUIRE(t.run("live", t.project, "live", issue29_live_states()) == 0);
}

// Item 2 at --ui-scale 1.5 (a 1920x1200 window, fonts and widgets 1.5 times larger).
TEST_CASE("window: issue 29 item 2: the take's Play is visible in every Live-tab state (UI scale 1.5)",
          "[app][window][issue29]") {
  if (!issue29_have("xvfb-run")) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue29Setup t("live15");
  REQUIRE(t.run("live15", t.project, "live15", "expect window.ui_scale == 1.5\n" + issue29_live_states(),
                "--ui-scale 1.5", "2000x1300x24") == 0);
}

// Item 4. The Open dialog lists characters (.glb, .gltf, .vrm) and projects (.tangible.json), not the other
// files of a folder, and starts in the folder it was last in, also after a restart. Main: the second run's
// dialog starts in the dragon's folder (dragon/), where there is no .vrm.
TEST_CASE("window: issue 29 item 4: the Open dialog lists a .vrm and starts in the last folder used",
          "[app][window][issue29]") {
  if (!issue29_have("xvfb-run")) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue29Setup t("open");
  const fs::path avatars = t.dir / "avatars";
  fs::create_directories(avatars / "plans");
  fs::copy_file(test::source_dir() / "assets/dancer_vrm1.vrm", avatars / "dancer_vrm1.vrm");
  fs::copy_file(t.project, avatars / "dragon.tangible.json");
  fs::copy_file(t.dir / "proj/plans/dragon.plan.json", avatars / "dragon.plan.json");  // a plan: not listed
  std::ofstream(avatars / "notes.txt") << "not a character\n";
  fs::create_directories(t.dir / "dragon");
  fs::copy_file(test::source_dir() / "assets/dragon.glb", t.dir / "dragon/dragon.glb");
  const std::string dialog = "key ctrl+o\nwait 3\n";
  const std::string listed =
      "expect open_dialog.files contains \"dancer_vrm1.vrm\"\n"
      "expect open_dialog.files contains \"dragon.tangible.json\"\n"
      "expect open_dialog.file_count == 2\n";
  // First run: into avatars/ by the path field, the VRM listed; open it.
  const std::string first =
      dialog + "click \"##path\"\nkey ctrl+a\ntype \"" + avatars.string() + "\"\nkey enter\nwait 3\n" +
      listed +
      "click dancer_vrm1.vrm\n"
      "wait 2\nclick Open\nwait 10\nexpect window.status_line contains \"dancer_vrm1.vrm\"\n";
  REQUIRE(t.run("open_first", t.dir / "dragon/dragon.glb", "open", first) == 0);
  // Second run, on the dragon of another folder: the dialog starts in avatars/.
  const std::string again = dialog + "expect open_dialog.folder == \"" + avatars.string() + "\"\n" + listed +
                            "key escape\nwait 3\nexpect window.popup_open == false\n";
  REQUIRE(t.run("open_again", t.dir / "dragon/dragon.glb", "open", again) == 0);
}

// Item 5. Help > Keyboard shortcuts lists every row of the shortcut table (the table the input handling
// reads), among them the issue's K, Ctrl+Z, Ctrl+Shift+Z, right-click to pin, Shift+drag and Ctrl+E; Escape
// closes it, and closes an open menu. Main: no such list (help.shortcuts is not published; its fixed list
// had neither K nor Ctrl+Z), and Escape leaves the File menu open.
TEST_CASE("window: issue 29 item 5: the shortcuts window lists every binding and Escape closes menus",
          "[app][window][issue29]") {
  if (!issue29_have("xvfb-run")) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue29Setup t("keys");
  std::string body =
      "click Help\nwait 2\nclick \"Keyboard shortcuts\"\nwait 3\n"
      "expect window.help_shortcuts == true\n"
      "save help.shortcut_table as rows\nexpect help.shortcut_rows == $rows\n"
      "expect help.shortcut_rows >= 20\n";
  for (const char* keys :
       {"K: Key", "Ctrl+Z: Undo", "Ctrl+Shift+Z, Ctrl+Y: Redo", "Right-click: Pin", "Shift+left drag: Twist",
        "Ctrl+E: Export", "Escape: Close", "F1: ", "Mouse wheel: Zoom",
        "Right drag, Middle drag, Shift+left drag: Pan", "Left arrow: Orbit left", "F: Frame"})
    body += "expect help.shortcuts contains \"" + std::string(keys) + "\"\n";
  body +=
      "key escape\nwait 3\nexpect window.help_shortcuts == false\n"
      "key f1\nwait 3\nexpect window.help_shortcuts == true\nkey f1\nwait 3\n"
      "click File\nwait 2\nexpect window.popup_open == true\nkey escape\nwait 3\n"
      "expect window.popup_open == false\n"
      "click Help\nwait 2\nexpect window.popup_open == true\nkey escape\nwait 3\n"
      "expect window.popup_open == false\n";
  REQUIRE(t.run("keys", test::source_dir() / "assets/dragon.glb", "keys", body) == 0);
}

// Item 7, with the X server's own input (xdotool), as a user's: a 1-ms click on Reduce (press, release 1 ms
// later: within one frame) starts the reduction, and a 1-ms tap of F1 opens the shortcuts. The window's
// script finds the button, then leaves the input to the X server (`real_input`) and waits. Main (the same
// xdotool input, no script): the click works (its GLFW backend keeps a press seen within a frame), the F1 tap
// is lost.
TEST_CASE("window: issue 29 item 7: a 1-ms click presses Reduce and a 1-ms key tap is seen",
          "[app][window][issue29]") {
  if (!issue29_have("xvfb-run") || !issue29_have("xdotool") || !issue29_have("python3")) {
    TANGIBLE_SKIP("xvfb-run, xdotool or python3 is not installed");
  }
  Issue29Setup t("quick");
  const fs::path where = t.dir / "where.json";
  const std::string body =
      "click Tangible/steps/Reduce\nwait 3\nhover Tangible/steps/Reduce/Reduce\n"
      "probe " +
      where.string() +
      "\nreal_input\n"
      "wait_until job.running == true seconds=60\nwait_job 200\nexpect plan.ready == true\n"
      "wait_until window.help_shortcuts == true seconds=60\n";
  const std::string window = t.environment("quick") + " " +
                             t.command("quick", test::source_dir() / "assets/dragon.glb", body);
  const fs::path harness = t.dir / "harness.sh";
  std::ofstream(harness) << "#!/bin/sh\n"
                         << window << " &\npid=$!\n"
                         << "n=0; while [ ! -f " << test::quote(where)
                         << " ] && [ $n -lt 600 ]; do sleep 0.1; n=$((n+1)); done\n"
                         << "xy=$(python3 -c \"import json,sys; "
                            "w=json.load(open(sys.argv[1]))['widgets']['Tangible/steps/Reduce/Reduce'];"
                            " print(int(w['x']+w['w']/2), int(w['y']+w['h']/2))\" "
                         << test::quote(where) << ")\n"
                         << "xdotool mousemove $xy sleep 0.5 mousedown 1 sleep 0.001 mouseup 1\n"
                         << "sleep 1\nxdotool keydown F1 sleep 0.001 keyup F1\n"
                         << "wait $pid\n";
  const std::string cmd = "timeout 300 xvfb-run -a -s '-screen 0 1400x900x24' sh " + test::quote(harness) +
                          " > " + test::quote(t.dir / "quick.log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  UNSCOPED_INFO(cmd << "\n" << issue29_read(harness) << "\n" << issue29_read(t.dir / "quick.log"));
  REQUIRE(status == 0);
}
