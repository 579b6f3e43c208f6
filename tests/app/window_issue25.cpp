// Issue 25's six defects in the window, one short scripted run each (app/gui/ui_script.h, under a virtual X
// server), as a new user met them with several characters in one sitting. Each of these scripts failed on
// the window before the application model (app/model/): checked by running them with main's c277f56 binary,
// the failing line is named at each test. The program's assets folder is a copy (TANGIBLE_ASSETS), so that
// what a defect would write there is seen and nothing of the source tree is touched.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool issue25_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string issue25_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The folders of one test: a copy of the program's assets, and three projects, each of the dragon with the
// shipped plan: proj/ (its copy of the dragon, the plan's rig.sha256 zeroed), other/ (its copy) and
// bundled/ (on the assets' dragon itself).
struct Issue25Setup {
  fs::path dir, assets, proj, other, bundled;
  explicit Issue25Setup(const std::string& name) {
    dir = fs::weakly_canonical(test::scratch_dir("window_issue25_" + name));
    assets = dir / "assets";
    fs::copy(test::source_dir() / "assets", assets, fs::copy_options::recursive);
    const std::string shipped = issue25_read(test::source_dir() / "assets/plans/dragon-diy.plan.json");
    std::string zeroed = shipped;
    const std::string sha = "4eec38fd72938f0d3fe96596eb8cd722bb0e65587bf4e653f1d12376a864abec";
    const size_t at = zeroed.find(sha);
    REQUIRE(at != std::string::npos);
    zeroed.replace(at, sha.size(), std::string(64, '0'));
    const auto project = [&](const std::string& folder, const std::string& character,
                             const std::string& plan) {
      fs::create_directories(dir / folder / "plans");
      std::ofstream(dir / folder / "plans/dragon.plan.json") << plan;
      std::ofstream(dir / folder / "dragon.tangible.json")
          << "{\"format\":\"tangible-project\",\"version\":1,\"character\":\"" << character
          << "\",\"plan\":\"plans/dragon.plan.json\"}\n";
      return dir / folder / "dragon.tangible.json";
    };
    fs::copy_file(test::source_dir() / "assets/dragon.glb", dir / "dragon-copy.glb");
    fs::create_directories(dir / "proj");
    fs::create_directories(dir / "other");
    fs::copy_file(dir / "dragon-copy.glb", dir / "proj/dragon.glb");
    fs::copy_file(dir / "dragon-copy.glb", dir / "other/dragon.glb");
    proj = project("proj", "dragon.glb", zeroed);
    other = project("other", "dragon.glb", shipped);
    bundled = project("bundled", (assets / "dragon.glb").string(), shipped);
  }

  // Runs the window on `file` ("" : none) with `body` after a settling wait; `config` names the config
  // folder (recent files), shared by the runs that continue one another. Returns the exit status.
  int run(const std::string& name, const fs::path& file, const std::string& config, const std::string& body) {
    const fs::path script = dir / (name + ".txt");
    std::ofstream(script) << "timeout 200\nwait 3\n" << body << "\n";
    const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 TANGIBLE_ASSETS=" + test::quote(assets) +
                            " XDG_CONFIG_HOME=" + test::quote(dir / ("config-" + config)) +
                            " XDG_DATA_HOME=" + test::quote(dir / "data") +
                            " timeout 300 xvfb-run -a -s '-screen 0 1400x900x24' " +
                            test::quote(test::tangible_exe()) + " " +
                            (file.empty() ? "" : test::quote(file)) + " --script " + test::quote(script) +
                            " > " + test::quote(dir / (name + ".log")) + " 2>&1";
    const int status = std::system(cmd.c_str());
    UNSCOPED_INFO(cmd << "\n" << issue25_read(script) << "\n" << issue25_read(dir / (name + ".log")));
    return status;
  }
};

std::string issue25_open(const fs::path& file) {
  return "key ctrl+o\nwait 3\nclick \"##path\"\nkey ctrl+a\ntype \"" + file.string() +
         "\"\nkey enter\nwait 5\n";
}

const char* const kIssue25Pose = "click Tangible/steps/Pose\nwait 3\nexpect puppet.ready == true\n";

}  // namespace

// Main: "expect puppet.time == 0 -> puppet.time = 1.42" (the cursor of the first character, moved on by K).
TEST_CASE("window: issue 25 defect 1: the next character starts with its own time cursor",
          "[app][window][issue25]") {
  if (!issue25_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue25Setup t("d1");
  const std::string body =
      std::string(kIssue25Pose) +
      "action puppet.time 0.92\nwait 1\nkey k\nwait 2\nexpect puppet.take_keys == 1\n" +
      issue25_open(t.other) + "click Discard\nwait 3\n" + kIssue25Pose +
      "expect puppet.time == 0\nexpect puppet.take_keys == 0\nexpect puppet.message == \"\"\n";
  REQUIRE(t.run("d1", t.proj, "d1", body) == 0);
}

// Main: the run passes, and assets/dragon-posed.glb appears (the Pose tab's default export path).
TEST_CASE("window: issue 25 defect 2: the Pose tab's export of the bundled dragon stays out of assets/",
          "[app][window][issue25]") {
  if (!issue25_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue25Setup t("d2");
  const auto glbs = [&t] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(t.assets)) n += e.path().extension() == ".glb";
    return n;
  };
  const int before = glbs();
  const std::string body = std::string(kIssue25Pose) +
                           "key k\nwait 2\nexpect puppet.take_keys == 1\nclick \"Export (Ctrl+E)\"\nwait 3\n"
                           "expect window.status_line contains \"exported 1 take(s)\"\n";
  REQUIRE(t.run("d2", t.bundled, "d2", body) == 0);
  CHECK(glbs() == before);
  CHECK(fs::exists(t.bundled.parent_path() / "dragon-takes.glb"));
}

// Main: "expect window.asking == false -> window.asking = true", in both runs (the exported take called
// unsaved by Open, and again when it came back from the journal after a restart).
TEST_CASE("window: issue 25 defect 3: an exported take is not unsaved, neither now nor after a restart",
          "[app][window][issue25]") {
  if (!issue25_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue25Setup t("d3");
  const std::string first =
      std::string(kIssue25Pose) +
      "key k\nwait 2\nclick \"Export (Ctrl+E)\"\nwait 3\nclick Tangible/steps/Live\nwait 3\n" +
      issue25_open(t.proj) + "expect window.asking == false\n";
  REQUIRE(t.run("d3_first", t.other, "d3", first) == 0);
  const std::string again = "expect window.status_line contains \"all exported before\"\n" +
                            issue25_open(t.proj) + "expect window.asking == false\n";
  REQUIRE(t.run("d3_again", t.other, "d3", again) == 0);
}

// Main: "expect plan.ready == true -> plan.ready = false" (the bare demo dragon).
TEST_CASE("window: issue 25 defect 4: after Quit > Save, tangible reopens the project with its plan",
          "[app][window][issue25]") {
  if (!issue25_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue25Setup t("d4");
  const std::string quit =
      std::string(kIssue25Pose) + "key k\nwait 2\nkey ctrl+q\nwait 3\nclick Save\nwait 5\n";
  REQUIRE(t.run("d4_quit", t.proj, "d4", quit) == 0);
  CHECK(fs::exists(t.proj.parent_path() / "dragon-takes.glb"));  // Save exported the take
  REQUIRE(t.run("d4_again", "", "d4",
                "expect plan.ready == true\nexpect window.status_line contains \"opened project\"\n") == 0);
}

// Main: "expect window.status_line contains "exported" -> "opened project dragon.tangible.json"".
TEST_CASE("window: issue 25 defect 5: File > Export (Ctrl+E) exports and says so", "[app][window][issue25]") {
  if (!issue25_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue25Setup t("d5");
  const std::string body =
      std::string(kIssue25Pose) +
      "key k\nwait 2\nkey ctrl+e\nwait 3\nexpect window.status_line contains \"exported\"\n"
      "expect window.status_line contains \"" +
      (t.proj.parent_path() / "dragon-takes.glb").string() + "\"\n";
  REQUIRE(t.run("d5", t.proj, "d5", body) == 0);
}

// Main: "expect window.status_line contains "rig.sha256" -> "opened project dragon.tangible.json"".
TEST_CASE("window: issue 25 defect 6: a plan whose rig checksum is not the character's opens with a warning",
          "[app][window][issue25]") {
  if (!issue25_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  Issue25Setup t("d6");
  const std::string body = "expect plan.ready == true\nexpect window.status_line contains \"warning: " +
                           (t.proj.parent_path() / "plans/dragon.plan.json").string() + ": rig.sha256\"\n";
  REQUIRE(t.run("d6", t.proj, "d6", body) == 0);
}
