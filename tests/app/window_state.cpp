// The window's state logic, without a window: the unsaved-work question before Quit/Open/New, the take
// journal (a crash's takes recovered, discarded ones not), the Reduce
// progress that only moves forward, part names, where outputs go, the version, the booklet captions' font.
// (The xvfb scenarios in tests/app/window_scenarios.cpp drive the same code through the real window.)
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

#include "app/caption_text.h"
#include "app/gui/reduction_progress_view.h"
#include "app/model/take_journal_recovery.h"
#include "app/gui/unsaved_work.h"
#include "app/output_location.h"
#include "app/part_names.h"
#include "app/ui_font_file.h"
#include "app/version.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;
using namespace tangible::app;

namespace {

ReductionProgress progress_report(const char* phase, int done, int total, int round = 1,
                                  double device = -1.0) {
  ReductionProgress p;
  p.phase = phase;
  p.done = done;
  p.total = total;
  p.round = round;
  p.device_error = device;
  p.current_error = 1.0;
  return p;
}

Plan two_part_plan() {
  Plan plan;
  plan.kit.splitters.push_back(SplitterType{"5-way", 1, {}, {}});
  PlanPart s;
  s.kind = PartKind::kSplitter;
  s.label = "S1";
  s.joint = 0;
  s.splitter_type = 0;
  PlanPart j;
  j.kind = PartKind::kJoint;
  j.label = "J2";
  j.joint = 1;
  j.parent = 0;
  PlanPart p;
  p.kind = PartKind::kSplitter;
  p.label = "P1";
  p.phantom = true;
  p.joint = 1;
  p.parent = 1;
  plan.parts = {s, j, p};
  return plan;
}

}  // namespace

TEST_CASE("unsaved work: nothing to lose runs the action at once, else save/discard/cancel",
          "[app][window]") {
  UnsavedWorkGuard guard;
  // Invalid: no action.
  CHECK(guard.request(GuardedAction::kNone, "", {true, 2}) == GuardedAction::kNone);
  CHECK_FALSE(guard.asking());
  // Nothing unsaved: the action runs now, no question.
  CHECK(guard.request(GuardedAction::kQuit, "", {}) == GuardedAction::kQuit);
  CHECK_FALSE(guard.asking());
  // An unsaved plan: the question is pending, nothing runs.
  CHECK(guard.request(GuardedAction::kOpen, "/x/fox.glb", {true, 0}) == GuardedAction::kNone);
  REQUIRE(guard.asking());
  CHECK(guard.pending() == GuardedAction::kOpen);
  CHECK(guard.work().describe() == "the device plan");
  // A second request while asking is refused (one question at a time).
  CHECK(guard.request(GuardedAction::kQuit, "", {true, 0}) == GuardedAction::kNone);
  CHECK(guard.pending() == GuardedAction::kOpen);
  // Cancel: nothing runs.
  CHECK(guard.cancel() == GuardedAction::kNone);
  CHECK_FALSE(guard.asking());
  // Discard: the action runs, the path kept for it.
  guard.request(GuardedAction::kOpen, "/x/fox.glb", {false, 2});
  CHECK(guard.work().describe() == "2 recorded takes");
  CHECK(guard.discard() == GuardedAction::kOpen);
  CHECK(guard.pending_path() == "/x/fox.glb");
  // A failed save keeps the question with the reason; a good one runs the action.
  guard.request(GuardedAction::kNew, "", {true, 1});
  CHECK(guard.work().describe() == "the device plan and 1 recorded take");
  CHECK(guard.saved(false, "disk full") == GuardedAction::kNone);
  CHECK(guard.asking());
  CHECK(guard.save_error() == "disk full");
  CHECK(guard.saved(true, "") == GuardedAction::kNew);
  CHECK_FALSE(guard.asking());
  // An edited blend-shape mapping alone asks too (it lives in the project), and is named with the rest.
  CHECK(guard.request(GuardedAction::kQuit, "", {false, 0, true}) == GuardedAction::kNone);
  REQUIRE(guard.asking());
  CHECK(guard.work().project());
  CHECK(guard.work().describe() == "the blend-shape mapping");
  CHECK(guard.discard() == GuardedAction::kQuit);
  guard.request(GuardedAction::kQuit, "", {true, 0, true});
  CHECK(guard.work().describe() == "the device plan and the blend-shape mapping");
  (void)guard.cancel();
  guard.request(GuardedAction::kQuit, "", {true, 3, true});
  CHECK(guard.work().describe() == "the device plan, the blend-shape mapping and 3 recorded takes");
  (void)guard.cancel();
}

TEST_CASE("reduce progress only moves forward, in named phases, with the complete device's error",
          "[app][window]") {
  ReductionProgressView v;
  v.start(0);
  CHECK(v.phase() == ReductionProgressView::kJoints);
  CHECK(v.fraction() == 0.0f);
  CHECK(v.device_error() < 0);
  // The reports of a real reduction restart their counts per phase and per round.
  const ReductionProgress reports[] = {
      progress_report("joints", 10, 40),          progress_report("joints", 40, 40),
      progress_report("local search", 0, 1),      progress_report("local search", 30, 30),
      progress_report("splitters", 0, 6),         progress_report("splitters", 6, 6),
      progress_report("joints", 2, 20, 2, 0.8),   progress_report("local search", 5, 5, 2, 0.8),
      progress_report("splitters", 3, 3, 2, 0.8), progress_report("done", 1, 1, 0, 0.7)};
  float last_fraction = 0.0f;
  int last_phase = 0;
  for (const ReductionProgress& r : reports) {
    v.feed(r, false);
    CHECK(v.fraction() >= last_fraction);
    CHECK(v.phase() >= last_phase);
    last_fraction = v.fraction();
    last_phase = v.phase();
    // The joints-only error (current_error) is never shown as the device's.
    CHECK(v.device_error() != 1.0);
  }
  CHECK(v.fraction() == 1.0f);
  CHECK(v.phase() == ReductionProgressView::kSplitters);
  CHECK(v.round() == 2);
  CHECK(v.device_error() == 0.7);
  CHECK(std::string(ReductionProgressView::phase_name(v.phase())) == "splitters");

  // With the curve: the reduction takes a share, then each nested reduction moves the bar on.
  ReductionProgressView c;
  c.start(3);
  c.feed(progress_report("done", 1, 1, 0, 0.5), false);
  const float after_reduction = c.fraction();
  CHECK(after_reduction > 0.0f);
  CHECK(after_reduction < 1.0f);
  last_fraction = after_reduction;
  for (int k = 0; k <= 3; ++k) {
    for (const ReductionProgress& r : reports) {
      c.feed(r, true);
      CHECK(c.fraction() >= last_fraction);
      last_fraction = c.fraction();
      CHECK(c.phase() == ReductionProgressView::kCurve);
    }
    c.feed(progress_report("curve", k, 3, 0), true);
    CHECK(c.fraction() >= last_fraction);
    last_fraction = c.fraction();
  }
  CHECK(c.fraction() == Approx(1.0f));
  CHECK(c.device_error() == 0.5);  // the nested reductions' figures are not the plan's
  CHECK(c.detail() == "error curve: 4 of 4 joint counts reduced");
}

TEST_CASE("parts are named as the plan does: label, bone, splitter type and node", "[app][window]") {
  const Plan plan = two_part_plan();
  Skeleton sk;
  sk.names = {"hips", "wing_upper_L"};
  sk.parents = {-1, 0};
  CHECK(part_display_name(plan, -1, &sk) == "part -1");
  CHECK(part_display_name(plan, 3, &sk) == "part 3");
  CHECK(part_display_name(plan, 0, &sk) == "S1 \xC2\xB7 5-way at hips");
  CHECK(part_display_name(plan, 1, &sk) == "J2 \xC2\xB7 wing_upper_L");
  CHECK(part_display_name(plan, 2, &sk) == "P1 \xC2\xB7 phantom at wing_upper_L");
  CHECK(part_display_name(plan, 1, nullptr) == "J2");
  CHECK(part_display_name(plan, 0, nullptr) == "S1 \xC2\xB7 5-way");
  // The part picker's default: the first joint, never a splitter with no sliders.
  CHECK(first_joint_part(plan) == 1);
  CHECK(first_joint_part(Plan{}) == 0);
}

TEST_CASE("outputs never go into the program's folders", "[app][window]") {
  const fs::path dir = test::scratch_dir("window_outputs");
  setenv("XDG_DATA_HOME", (dir / "data").c_str(), 1);
  CHECK(user_output_root() == (dir / "data" / "tangible").string());
  // The bundled demo lives in the program's assets: its outputs go to the per-user folder.
  const std::string demo = (test::source_dir() / "assets" / "dragon.glb").string();
  CHECK(inside_program_folders(demo));
  CHECK(output_folder_for(demo) == (dir / "data" / "tangible" / "dragon").string());
  CHECK(output_folder_for((test::source_dir() / "assets" / "dragon.tangible.json").string()) ==
        (dir / "data" / "tangible" / "dragon").string());
  // The user's own file in a writable folder: beside it.
  const fs::path mine = dir / "mine" / "Fox.glb";
  fs::create_directories(mine.parent_path());
  CHECK_FALSE(inside_program_folders(mine.string()));
  CHECK(output_folder_for(mine.string()) == fs::weakly_canonical(mine.parent_path()).string());
  // A read-only folder of the user's: the per-user folder.
  const fs::path locked = dir / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  if (access(locked.c_str(), W_OK) != 0)  // root writes anyway: nothing to check then
    CHECK(output_folder_for((locked / "Horse.glb").string()) ==
          (dir / "data" / "tangible" / "Horse").string());
  fs::permissions(locked, fs::perms::owner_all);
  unsetenv("XDG_DATA_HOME");
}

TEST_CASE("the version shown in Help > About is the project's", "[app][window]") {
  std::ifstream in(test::source_dir() / "CMakeLists.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  std::smatch m;
  const std::string text = ss.str();
  REQUIRE(std::regex_search(text, m, std::regex(R"(project\(Tangible VERSION ([0-9.]+))")));
  CHECK(m[1].str() == kTangibleVersion);
}

TEST_CASE("booklet captions are drawn with the window's TrueType font", "[app][window]") {
  const std::string font = ui_font_file();
  if (font.empty()) {
    TANGIBLE_SKIP("no TrueType font installed (fonts-dejavu-core)");
  }
  render::Image image;
  image.width = 512;
  image.height = 384;
  image.rgba.assign(static_cast<size_t>(image.width) * image.height * 4, 250);
  CHECK_FALSE(draw_caption(image, "/nonexistent.ttf", "x", "").ok());
  const std::vector<uint8_t> blank = image.rgba;
  REQUIRE(draw_caption(image, font, "Step 1 of 9: J2 \xC2\xB7 wing_upper_L", "Set J2 to: bend A 35\xC2\xB0.")
              .ok());
  // Ink in the top left, grey levels between paper and ink (anti-aliased, not a 1-bit pixel font), none
  // in the bottom half.
  int ink = 0, grey = 0, below = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t v = image.rgba[4 * (static_cast<size_t>(y) * image.width + x)];
      if (v == 250) continue;
      if (y > image.height / 2) ++below;
      ++ink;
      grey += v > 80 && v < 220;
    }
  CHECK(ink > 500);
  CHECK(grey > 100);
  CHECK(below == 0);
  CHECK(image.rgba != blank);
}

namespace {

// A take of one key on a 2-joint, 1-root skeleton, journaled as the Live panel does (a fresh journal, then
// the recorder's events appended), and the journal left open: what a session holds when it crashes.
struct JournaledTake {
  Recorder recorder{2, 1};
  std::unique_ptr<io::TakeJournalWriter> journal;
  std::string path;
  explicit JournaledTake(const std::string& dir) : path((test::scratch_dir(dir) / "dragon.takes.journal").string()) {
    auto w = io::TakeJournalWriter::create(path, 2, 1);
    REQUIRE(w.ok());
    journal = std::make_unique<io::TakeJournalWriter>(std::move(w.value()));
    REQUIRE(recorder.begin_take("take 1", TakeMode::kKeyframe).ok());
    TakeKey key;
    key.rotations.assign(2, Eigen::Quaterniond::Identity());
    key.root_translations.assign(1, Eigen::Vector3d::Zero());
    REQUIRE(recorder.add_key(std::move(key)).ok());
    recorder.end_take();
    REQUIRE(journal->append(recorder.drain_events()).ok());
  }
};

}  // namespace

TEST_CASE("take journal: a crash's takes come back on reopening, discarded ones do not", "[app][window]") {
  SECTION("no journal, an empty path, another skeleton's journal: nothing recovered") {
    Recorder r(2, 1);
    CHECK(recover_journal_takes(r, "").value() == 0);
    CHECK(recover_journal_takes(r, (test::scratch_dir("journal_none") / "absent.journal").string()).value() == 0);
    JournaledTake other("journal_other");
    Recorder bigger(3, 1);
    CHECK(recover_journal_takes(bigger, other.path).value() == 0);
    CHECK(bigger.takes().empty());
    std::unique_ptr<io::TakeJournalWriter> none;
    CHECK(discard_journal_takes(r, none, "").ok());  // nothing to remove is not an error
    CHECK(discard_journal_takes(r, none, (test::scratch_dir("journal_none") / "absent.journal").string()).ok());
  }
  SECTION("a journal that is not one: the error names the file") {
    const fs::path bad = test::scratch_dir("journal_bad") / "dragon.takes.journal";
    std::ofstream(bad) << "not a journal";
    Recorder r(2, 1);
    auto n = recover_journal_takes(r, bad.string());
    REQUIRE_FALSE(n.ok());
    CHECK(n.error().find(bad.string()) != std::string::npos);
  }
  SECTION("a crash (no answer): reopening recovers the take") {
    JournaledTake crashed("journal_crash");
    crashed.journal.reset();  // the process ends: the file stays
    Recorder reopened(2, 1);
    CHECK(recover_journal_takes(reopened, crashed.path).value() == 1);
    REQUIRE(reopened.takes().size() == 1);
    CHECK(reopened.takes()[0].name == "take 1");
  }
  SECTION("Discard: the takes and their journal go, reopening recovers nothing") {
    JournaledTake discarded("journal_discard");
    REQUIRE(discard_journal_takes(discarded.recorder, discarded.journal, discarded.path).ok());
    CHECK(discarded.recorder.takes().empty());
    CHECK_FALSE(discarded.journal);
    CHECK_FALSE(fs::exists(discarded.path));
    Recorder reopened(2, 1);
    CHECK(recover_journal_takes(reopened, discarded.path).value() == 0);
    CHECK(reopened.takes().empty());
  }
  SECTION("Discard while recording: the take being recorded goes too") {
    JournaledTake recording("journal_discard_recording");
    REQUIRE(recording.recorder.begin_take("take 2", TakeMode::kContinuous).ok());
    REQUIRE(recording.journal->append(recording.recorder.drain_events()).ok());
    REQUIRE(discard_journal_takes(recording.recorder, recording.journal, recording.path).ok());
    CHECK_FALSE(recording.recorder.recording());
    CHECK(recording.recorder.takes().empty());
    CHECK_FALSE(recording.recorder.has_pending_events());
    Recorder reopened(2, 1);
    CHECK(recover_journal_takes(reopened, recording.path).value() == 0);
  }
}
