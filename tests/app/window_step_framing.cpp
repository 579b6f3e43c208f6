// Issue 29 item 3 in the window: on every step of the Instructions tab the new part shows (at least half of
// its silhouette unoccluded) and every part of the step is inside the 3D view, both measured from an id
// picture of the tab's camera (instructions.new_part_visible, instructions.parts_inside). The demo dragon
// (reduced in the window with the default kit: the last step, J8 behind J1 and J4, J2 and J7 cut at
// the right edge) and a corpus human without bone names (RiggedFigure). On main neither value was published
// and the camera framed only the new part and the one it plugs into.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool step_framing_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string step_framing_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Reduces `file` in the window, then walks every step of the Instructions tab asserting the two values.
// `steps`: how many steps the device has (the window's reduction is deterministic).
int step_framing_run(const std::string& name, const fs::path& file, int steps) {
  const fs::path dir = test::scratch_dir("window_step_framing_" + name);
  std::string s = "timeout 280\nwait 3\nclick Tangible/steps/Reduce\nclick Tangible/steps/Reduce/Reduce\nwait 2\n";
  s += "wait_job 200\nwait 2\nclick Tangible/steps/Instructions\nwait 3\n";
  for (int i = 1; i <= steps; ++i) {
    s += "expect instructions.step == " + std::to_string(i) + "\n";
    s += "expect instructions.new_part_visible >= 0.5\nexpect instructions.parts_inside == true\n";
    if (i < steps) s += "click \"Next >\"\nwait 3\n";
  }
  s += "screenshot " + (dir / "last_step.png").string() + "\n";
  const fs::path script = dir / "script.txt";
  std::ofstream(script) << s;
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " XDG_DATA_HOME=" + test::quote(dir / "data") +
                          " timeout 300 xvfb-run -a -s '-screen 0 1400x900x24' " +
                          test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
                          test::quote(script) + " > " + test::quote(dir / "run.log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  UNSCOPED_INFO(cmd << "\n" << step_framing_read(dir / "run.log"));
  return status;
}

}  // namespace

TEST_CASE("window: every instruction step of the dragon shows its new part and all its parts",
          "[app][window][instructions]") {
  if (!step_framing_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  CHECK(step_framing_run("dragon", test::source_dir() / "assets/dragon.glb", 10) == 0);
}

TEST_CASE("window: every instruction step of a corpus human shows its new part and all its parts",
          "[app][window][instructions][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!step_framing_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  CHECK(step_framing_run("riggedfigure", test::corpus_dir() / "RiggedFigure/RiggedFigure.glb", 10) == 0);
}
