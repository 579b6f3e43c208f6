// Issue 25's defects in the window, driven by the scripted input harness (app/gui/ui_script.h) under a
// virtual X server, as a new user met them with several characters in one sitting:
//   6. a project whose plan's rig.sha256 is not the character's opens with the warning on the status line;
//   5. File > Export (Ctrl+E) exists and the status line says what it did;
//   3. after it nothing is unsaved: opening another file asks nothing, and the take that comes back from
//      the journal when the project is opened again is called exported, not lost;
//   2. the bundled dragon's export path is in the per-user data folder, never in assets/, and the Pose
//      tab's Export button, for a project on the bundled dragon, writes beside the project, not in assets/;
//   1. the next character keeps nothing of the Pose tab: time cursor, message, export path;
//   4. `tangible` started again without a file reopens the last project, plan included.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/project_json.h"
#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool document_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string document_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs the window on `file` ("" : none) with `script` in the private config and data folders of `dir`.
int run_document_script(const fs::path& dir, const std::string& name, const std::string& file,
                        const std::string& script) {
  const fs::path script_path = dir / (name + ".txt");
  std::ofstream(script_path) << script;
  const std::string cmd =
      "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
      " XDG_DATA_HOME=" + test::quote(dir / "data") + " timeout 300 xvfb-run -a -s '-screen 0 1400x900x24' " +
      test::quote(test::tangible_exe()) + " " + (file.empty() ? "" : test::quote(file)) + " --script " +
      test::quote(script_path) + " > " + test::quote(dir / (name + ".log")) + " 2>&1";
  const int status = std::system(cmd.c_str());
  UNSCOPED_INFO(cmd << "\n" << document_read(script_path) << "\n" << document_read(dir / (name + ".log")));
  return status;
}

}  // namespace

TEST_CASE("window: one document at a time: plan warning, File > Export, nothing inherited, session restore",
          "[app][window][document]") {
  if (!document_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = fs::weakly_canonical(test::scratch_dir("window_document"));
  const fs::path proj = dir / "proj";
  fs::create_directories(proj / "plans");
  fs::copy_file(test::source_dir() / "assets/dragon.glb", proj / "dragon.glb");
  // The shipped plan with its rig checksum zeroed (as if the character had been re-exported since).
  std::string plan = document_read(test::source_dir() / "assets/plans/dragon-diy.plan.json");
  const std::string sha = "4eec38fd72938f0d3fe96596eb8cd722bb0e65587bf4e653f1d12376a864abec";
  const size_t at = plan.find(sha);
  REQUIRE(at != std::string::npos);
  plan.replace(at, sha.size(), std::string(64, '0'));
  std::ofstream(proj / "plans/dragon.plan.json") << plan;
  io::Project project;
  project.character = "dragon.glb";
  project.plan = "plans/dragon.plan.json";
  const std::string project_path = (proj / "dragon.tangible.json").string();
  REQUIRE(io::write_project(project, project_path).ok());
  const std::string demo = (test::source_dir() / "assets/dragon.glb").string();
  // A project of the user's on the bundled dragon itself (its glTF in the program's assets/ folder).
  const fs::path bundled = dir / "bundled";
  fs::create_directories(bundled / "plans");
  fs::copy_file(test::source_dir() / "assets/plans/dragon-diy.plan.json", bundled / "plans/dragon.plan.json");
  io::Project on_bundled;
  on_bundled.character = demo;
  on_bundled.plan = "plans/dragon.plan.json";
  const std::string bundled_path = (bundled / "dragon.tangible.json").string();
  REQUIRE(io::write_project(on_bundled, bundled_path).ok());
  const auto assets_glbs = [] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(test::source_dir() / "assets"))
      if (e.path().extension() == ".glb") names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> glbs_before = assets_glbs();
  const std::string open = "key ctrl+o\nwait 3\nclick \"##path\"\nkey ctrl+a\ntype \"";
  const std::string opened = "\"\nkey enter\nwait 5\n";

  std::string a = "timeout 200\nwait 3\n";
  // 6. The plan's warning on the status line.
  a += "expect plan.ready == true\n";
  a += "expect window.status_line contains \"opened project dragon.tangible.json\"\n";
  a += "expect window.status_line contains \"warning: " + (proj / "plans/dragon.plan.json").string() +
       ": rig.sha256\"\n";
  // A key at 0.92 s in the Pose tab.
  a += "click Tangible/steps/Pose\nwait 3\nexpect puppet.ready == true\n";
  a += "action puppet.time 0.92\nwait 1\nkey k\nwait 2\nexpect puppet.take_keys == 1\n";
  a += "expect window.unexported_takes == 1\n";
  // 5. File > Export (Ctrl+E) into the document's folder; the status line says so.
  a += "key ctrl+e\nwait 3\n";
  a += "expect window.status_line contains \"exported 1 take(s)\"\n";
  a += "expect window.status_line contains \"" + (proj / "dragon-takes.glb").string() + "\"\n";
  // 3. Nothing unsaved: opening the bundled dragon asks nothing.
  a += "expect window.unexported_takes == 0\n";
  a += open + demo + opened;
  a += "expect window.asking == false\nexpect window.status_line contains \"opened dragon.glb\"\n";
  // 2. Its export path is in the per-user data folder.
  a += "expect window.export_path == \"" + (dir / "data/tangible/dragon/dragon-takes.glb").string() + "\"\n";
  // 1. Nothing of the previous character: the time cursor, the message, the keys.
  a += "click Tangible/steps/Pose\nwait 3\n";
  a += "expect puppet.time == 0\nexpect puppet.message == \"\"\nexpect puppet.take_keys == 0\n";
  // 2. The Pose tab's Export button on the bundled dragon's project: beside the project.
  a += open + bundled_path + opened + "expect window.asking == false\nexpect plan.ready == true\n";
  a += "click Tangible/steps/Pose\nwait 3\nexpect puppet.ready == true\nexpect puppet.time == 0\n";
  a += "key k\nwait 2\nexpect puppet.take_keys == 1\nclick \"Export (Ctrl+E)\"\nwait 3\n";
  a += "expect window.status_line contains \"" + (bundled / "dragon-takes.glb").string() + "\"\n";
  // 3. The project again: its exported take comes back from the journal as exported.
  a += open + project_path + opened;
  a += "expect window.asking == false\n";
  a += "expect window.status_line contains \"recovered 1 take(s)\"\n";
  a += "expect window.status_line contains \"all exported before\"\n";
  a += "expect window.unexported_takes == 0\n";
  REQUIRE(run_document_script(dir, "first", project_path, a) == 0);
  CHECK(fs::exists(proj / "dragon-takes.glb"));
  CHECK(fs::exists(bundled / "dragon-takes.glb"));
  CHECK(assets_glbs() == glbs_before);  // nothing written into the program's assets/

  // 4. Started again without a file: the last project, with its plan.
  std::string b = "timeout 100\nwait 3\n";
  b += "expect window.status_line contains \"opened project dragon.tangible.json\"\n";
  b += "expect plan.ready == true\n";
  REQUIRE(run_document_script(dir, "restart", "", b) == 0);
}
