// Issue 29 item 6 in the window: words a novice reads. A corpus human whose bones are unnamed (RiggedFigure:
// the importer calls them node2..node20) has its parts and the booklet's steps named by human bone, the Reduce
// tab says how many sample poses the reduction takes and where to change it, and the Live tab says what the
// bones without a joint do in plain words (the method in the tooltip). A character whose clips play over a
// default pose other than the bind pose (the corpus Snake) has the Inspect note in plain words. On main the
// parts read "J7 · node7", the steps "It branches at "node2"", the Live line "Bones without a joint: auto: ...",
// and none of these texts was published.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "record_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool plain_words_have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string plain_words_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int plain_words_run(const fs::path& dir, const std::string& name, const fs::path& file, const std::string& body) {
  const fs::path script = dir / (name + ".txt");
  std::ofstream(script) << "timeout 250\nwait 3\n" << body;
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " XDG_DATA_HOME=" + test::quote(dir / "data") +
                          " timeout 300 xvfb-run -a -s '-screen 0 1400x900x24' " +
                          test::quote(test::tangible_exe()) + " " + test::quote(file) + " --script " +
                          test::quote(script) + " > " + test::quote(dir / (name + ".log")) + " 2>&1";
  const int status = std::system(cmd.c_str());
  UNSCOPED_INFO(cmd << "\n" << plain_words_read(script) << "\n" << plain_words_read(dir / (name + ".log")));
  return status;
}

}  // namespace

TEST_CASE("window: plain words for unnamed bones, the sample poses used and the fill", "[app][window][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!plain_words_have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_plain_words");
  std::string s;
  // Reduce: before, how many of the sample poses the reduction takes; set it to 1 of the file's 2.
  s += "click Tangible/steps/Reduce\nwait 2\n";
  s += "expect reduce.samples_text contains \"2 sample poses from the ticked clips; the reduction uses all of "
       "them\"\n";
  s += "click \"Sample poses used\"\nkey ctrl+a\ntype \"1\"\nkey enter\nwait 2\n";
  s += "expect reduce.samples_text contains \"the reduction uses 1 of them\"\n";
  s += "click Tangible/steps/Reduce/Reduce\nwait 2\nwait_job 150\nwait 3\n";
  s += "expect reduce.used_text contains \"from 1 of the 2 sample poses\"\n";
  s += "expect reduce.used_text contains \"change it under \\\"Sample poses used\\\"\"\n";
  // Parts named by human bone, never by "node<N>".
  s += "expect reduce.parts contains \"J1 \xC2\xB7 \"\n";
  s += "expect reduce.parts contains \"upper leg\"\n";
  s += "expect reduce.parts contains \"S1 \xC2\xB7 5-way at hips\"\n";
  s += "screenshot " + (dir / "reduce.png").string() + "\n";
  // The booklet's first step in the Instructions tab.
  s += "click Tangible/steps/Instructions\nwait 3\n";
  s += "expect instructions.current == \"S1 \xC2\xB7 5-way at hips\"\n";
  s += "expect instructions.text contains \"It branches at \\\"hips\\\".\"\n";
  // Live: the fill in plain words, the method in the tooltip.
  s += "click Tangible/steps/Live\nwait 2\nclick \"Virtual device\"\nwait 3\n";
  s += "expect live.fill_text contains \"The other \"\n";
  s += "expect live.fill_text contains \" bones follow your sample poses\"\n";
  s += "move @live.fill\nwait 3\nexpect live.tooltip contains \"Method: auto\"\n";
  s += "screenshot " + (dir / "live.png").string() + "\n";
  CHECK(plain_words_run(dir, "riggedfigure", test::corpus_dir() / "RiggedFigure/RiggedFigure.glb", s) == 0);

  // Inspect: the default-pose note says what it means; the file's wording stays on hover.
  std::string n = "click Tangible/steps/Inspect\nwait 2\n";
  n += "expect inspect.notes contains \"12 of the 15 bones stand a little differently\"\n";
  n += "expect inspect.notes contains \"Nothing to do\"\n";
  n += "screenshot " + (dir / "inspect.png").string() + "\n";
  CHECK(plain_words_run(dir, "snake", test::corpus_dir() / "QuaterniusSnake/Snake.glb", n) == 0);
}
