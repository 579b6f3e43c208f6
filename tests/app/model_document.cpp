// The application model (app/model/) without a window: the undo stack, the export marks, a document's keys
// with undo/redo across pose and key edits, the one export, a second character's document, journal recovery
// of exported and unexported takes, session restore and a plan's warnings. Issue 25's defects, each named.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "app/assets_dir.h"
#include "app/model/document.h"
#include "app/model/key_edits.h"
#include "app/model/plan_load.h"
#include "app/model/session_export.h"
#include "app/model/session_restore.h"
#include "app/model/take_ledger.h"
#include "app/model/undo_stack.h"
#include "core/puppet/puppet_session.h"
#include "io/gltf_import.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;
using namespace tangible::app;

namespace {

std::shared_ptr<const Rig> model_dragon(const fs::path& where) {
  fs::copy_file(test::source_dir() / "assets/dragon.glb", where, fs::copy_options::overwrite_existing);
  auto rig = io::import_gltf(where.string());
  REQUIRE(rig.ok());
  return std::make_shared<const Rig>(std::move(rig.value()));
}

// The shipped plan of the dragon, beside the copy: `dir`/plans/dragon.plan.json naming ../dragon.glb.
Plan model_dragon_plan(const fs::path& dir) {
  fs::create_directories(dir / "plans");
  fs::copy_file(test::source_dir() / "assets/plans/dragon-diy.plan.json", dir / "plans/dragon.plan.json",
                fs::copy_options::overwrite_existing);
  auto rig = io::import_gltf((dir / "dragon.glb").string());
  REQUIRE(rig.ok());
  auto plan = load_plan_for(rig.value(), (dir / "plans/dragon.plan.json").string());
  REQUIRE(plan.ok());
  return plan->plan;
}

std::string model_read(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// XDG_DATA_HOME for one test (the per-user output folder), restored at the end.
struct ModelDataHome {
  explicit ModelDataHome(const fs::path& dir) { setenv("XDG_DATA_HOME", dir.c_str(), 1); }
  ~ModelDataHome() { unsetenv("XDG_DATA_HOME"); }
};

}  // namespace

TEST_CASE("model: export marks: a bad marks file is an error naming the file and line", "[app][model]") {
  const fs::path dir = test::scratch_dir("model_marks");
  const std::string path = (dir / "x.takes.journal.exported").string();
  SECTION("no file: no marks") {
    auto m = read_export_marks(path);
    REQUIRE(m.ok());
    CHECK(m->empty());
  }
  SECTION("wrong header") {
    std::ofstream(path) << "something else\n1 2\n";
    auto m = read_export_marks(path);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().find(path + ": line 1") == 0);
  }
  SECTION("a line that is not 'id fingerprint'") {
    std::ofstream(path) << "tangible-exported-takes 1\n3 99\nfour 5\n";
    auto m = read_export_marks(path);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().find(path + ": line 3") == 0);
    CHECK(m.error().find("'four 5'") != std::string::npos);
  }
  SECTION("a negative id, trailing fields") {
    std::ofstream(path) << "tangible-exported-takes 1\n-1 5\n";
    CHECK_FALSE(read_export_marks(path).ok());
    std::ofstream(path) << "tangible-exported-takes 1\n1 5 6\n";
    CHECK_FALSE(read_export_marks(path).ok());
  }
  SECTION("written marks read back") {
    REQUIRE(write_export_marks(path, {{2, 17}, {5, 18446744073709551615ull}}).ok());
    auto m = read_export_marks(path);
    REQUIRE(m.ok());
    CHECK(m->size() == 2);
    CHECK(m->at(2) == 17);
    CHECK(m->at(5) == 18446744073709551615ull);
  }
}

TEST_CASE("model: undo stack: edits undo and redo in order, a new edit clears redo", "[app][model]") {
  UndoStack undo;
  CHECK(undo.undo() == "nothing to undo");
  CHECK(undo.redo() == "nothing to redo");
  int value = 0;
  const auto set_edit = [&value](EditKind kind, int from, int to) {
    return Edit{kind,
                [&value, from] {
                  value = from;
                  return true;
                },
                [&value, to] {
                  value = to;
                  return true;
                }};
  };
  value = 1;
  undo.push(set_edit(EditKind::kPose, 0, 1));
  value = 2;
  undo.push(set_edit(EditKind::kKeys, 1, 2));
  CHECK(undo.undo() == "undo (keys)");
  CHECK(value == 1);
  CHECK(undo.undo() == "undo (pose)");
  CHECK(value == 0);
  CHECK_FALSE(undo.can_undo());
  CHECK(undo.redo() == "redo (pose)");
  CHECK(value == 1);
  value = 7;
  undo.push(set_edit(EditKind::kKeys, 1, 7));  // a new edit: the keys' redo is gone
  CHECK_FALSE(undo.can_redo());
  CHECK(undo.undo_size() == 2);
  undo.forget(EditKind::kPose);
  CHECK(undo.undo_size() == 1);
}

TEST_CASE("model: undo stack drops an edit that no longer applies", "[app][model]") {
  UndoStack undo;
  int value = 0;
  undo.push({EditKind::kPose,
             [&value] {
               value = -1;
               return true;
             },
             [] { return true; }});
  undo.push({EditKind::kKeys, [] { return false; }, [] { return false; }});  // its take was deleted
  CHECK(undo.undo() == "undo (pose)");                                       // the dead one is skipped
  CHECK(value == -1);
  CHECK_FALSE(undo.can_undo());
}

TEST_CASE("model: a take's fingerprint changes with each edit of its keys", "[app][model]") {
  Recorder rec(2, 1);
  auto id = rec.begin_take("t", TakeMode::kKeyframe);
  REQUIRE(id.ok());
  rec.end_take();
  TakeKey k;
  k.rotations.assign(2, Eigen::Quaterniond::Identity());
  k.root_translations.assign(1, Eigen::Vector3d::Zero());
  REQUIRE(rec.insert_key(*id, k).ok());
  const uint64_t one = take_fingerprint(*rec.find_take(*id));
  k.time = 1.0;
  REQUIRE(rec.insert_key(*id, k).ok());
  const uint64_t two = take_fingerprint(*rec.find_take(*id));
  CHECK(one != two);
  k.rotations[1] = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  REQUIRE(rec.insert_key(*id, k).ok());  // replaces the key at 1 s: same count, other content
  CHECK(rec.find_take(*id)->keys.size() == 2);
  CHECK(take_fingerprint(*rec.find_take(*id)) != two);
}

// Defect 2: the Pose tab's export went into the program's own assets/ folder by default.
TEST_CASE("model: a bundled character's document exports to the per-user folder, never into assets/",
          "[app][model]") {
  const fs::path dir = test::scratch_dir("model_assets_output");
  ModelDataHome home(dir / "data");
  auto rig = io::import_gltf(demo_character_path());
  REQUIRE(rig.ok());
  auto doc = document_for(std::make_shared<const Rig>(std::move(rig.value())), demo_character_path());
  const fs::path assets = fs::weakly_canonical(assets_dir());
  CHECK(doc->export_path == (dir / "data/tangible/dragon/dragon-takes.glb").string());
  CHECK(doc->takes.journal_path() == (dir / "data/tangible/dragon/dragon.takes.journal").string());
  CHECK(fs::weakly_canonical(doc->export_path).string().rfind(assets.string(), 0) != 0);
  // A user's own character: beside it.
  auto mine = document_for(model_dragon(dir / "dragon.glb"), (dir / "dragon.glb").string());
  CHECK(mine->export_path == (fs::weakly_canonical(dir) / "dragon-takes.glb").string());
}

// A VRM avatar's takes export into a .vrm (our export keeps its VRM extensions), not a .glb that hides them.
TEST_CASE("model: a VRM avatar's document exports its takes into a .vrm", "[app][model]") {
  const fs::path dir = test::scratch_dir("model_vrm_output");
  ModelDataHome home(dir / "data");
  const std::string vrm = (fs::path(assets_dir()) / "dancer_vrm1.vrm").string();
  auto rig = io::import_gltf(vrm);
  REQUIRE(rig.ok());
  auto doc = document_for(std::make_shared<const Rig>(std::move(rig.value())), vrm);
  CHECK(doc->export_path == (dir / "data/tangible/dancer_vrm1/dancer_vrm1-takes.vrm").string());
}

TEST_CASE("model: keys at the cursor, undo and redo across pose and key edits", "[app][model]") {
  const fs::path dir = test::scratch_dir("model_keys");
  auto rig = model_dragon(dir / "dragon.glb");
  const Plan plan = model_dragon_plan(dir);
  auto puppet = PuppetSession::create(*rig, plan);
  REQUIRE(puppet.ok());
  PuppetSession& ps = *puppet;
  Document doc(rig, (dir / "dragon.glb").string(), dir.string());

  SECTION("invalid: delete, move or copy a key before the first one") {
    CHECK_FALSE(delete_key(doc, 0).ok());
    CHECK_FALSE(move_key(doc, 0, 1.0).ok());
    CHECK_FALSE(copy_key_to_cursor(doc, 0).ok());
    CHECK_FALSE(doc.undo.can_undo());
  }
  SECTION("a take being recorded blocks keys") {
    REQUIRE(doc.takes.recorder().begin_take("live", TakeMode::kContinuous).ok());
    auto r = set_key_at_cursor(doc, ps.key(0));
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("being recorded") != std::string::npos);
  }
  SECTION("pose edit, key, pose edit, key; undo all four and redo them") {
    const Pose bind = ps.pose();
    ps.begin_edit();
    ps.rotate_driven(0, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())));
    REQUIRE(ps.end_edit());
    record_pose_edit(doc, ps);
    const Pose first = ps.pose();
    auto k1 = set_key_at_cursor(doc, ps.key(0));
    REQUIRE(k1.ok());
    CHECK(k1->message == "key at 0.00 s");
    CHECK(doc.keys.time == Approx(0.5));
    ps.begin_edit();
    ps.rotate_driven(0, Eigen::Quaterniond(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX())));
    REQUIRE(ps.end_edit());
    record_pose_edit(doc, ps);
    REQUIRE(set_key_at_cursor(doc, ps.key(0)).ok());
    const Take* t = edited_take(doc);
    REQUIRE(t);
    CHECK(t->keys.size() == 2);
    CHECK(doc.undo.undo_size() == 4);

    CHECK(doc.undo.undo() == "undo (keys)");
    CHECK(edited_take(doc)->keys.size() == 1);
    CHECK(doc.undo.undo() == "undo (pose)");
    CHECK(ps.pose().local[ps.retarget().bones[0]].rotation.isApprox(
        first.local[ps.retarget().bones[0]].rotation));
    CHECK(doc.undo.undo() == "undo (keys)");
    CHECK(edited_take(doc)->keys.empty());
    CHECK(doc.undo.undo() == "undo (pose)");
    CHECK(ps.pose().local[ps.retarget().bones[0]].rotation.isApprox(
        bind.local[ps.retarget().bones[0]].rotation));
    CHECK_FALSE(doc.undo.can_undo());

    CHECK(doc.undo.redo() == "redo (pose)");
    CHECK(doc.undo.redo() == "redo (keys)");
    CHECK(edited_take(doc)->keys.size() == 1);
    CHECK(doc.undo.redo() == "redo (pose)");
    CHECK(doc.undo.redo() == "redo (keys)");
    CHECK(edited_take(doc)->keys.size() == 2);
    CHECK_FALSE(doc.undo.can_redo());
  }
  SECTION("move, copy and delete keys, each one undo step") {
    REQUIRE(set_key_at_cursor(doc, ps.key(0)).ok());
    REQUIRE(set_key_at_cursor(doc, ps.key(0)).ok());  // at 0.5 s
    REQUIRE(move_key(doc, 1, 2.0).ok());
    CHECK(edited_take(doc)->keys[1].time == Approx(2.0));
    doc.keys.time = 1.0;
    REQUIRE(copy_key_to_cursor(doc, 0).ok());
    CHECK(edited_take(doc)->keys.size() == 3);
    CHECK(doc.keys.time == Approx(1.0));  // a copy leaves the cursor
    REQUIRE(delete_key(doc, 2).ok());
    CHECK(edited_take(doc)->keys.size() == 2);
    CHECK_FALSE(move_key(doc, 5, 1.0).ok());
    doc.undo.undo();
    doc.undo.undo();
    doc.undo.undo();
    CHECK(edited_take(doc)->keys[1].time == Approx(0.5));
  }
}

// Defect 3 (first half): after the Pose tab's "Export take", Open still called the take unsaved.
TEST_CASE("model: the one export writes every take, afterwards nothing is unsaved until a take changes",
          "[app][model]") {
  const fs::path dir = test::scratch_dir("model_export");
  auto rig = model_dragon(dir / "dragon.glb");
  Document doc(rig, (dir / "dragon.glb").string(), (dir / "out").string());
  SECTION("invalid: nothing recorded, only an empty take") {
    auto r = export_session(doc);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("no takes to export") == 0);
    REQUIRE(doc.takes.recorder().begin_take("empty", TakeMode::kKeyframe).ok());
    doc.takes.recorder().end_take();
    auto e = export_session(doc);
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().find("'empty'") != std::string::npos);
  }
  SECTION("an unwritable export path") {
    TakeKey k;
    k.rotations.assign(rig->skeleton.joint_count(), Eigen::Quaterniond::Identity());
    for (int r : rig->skeleton.roots())
      k.root_translations.push_back(rig->skeleton.bind_local[r].translation);
    REQUIRE(set_key_at_cursor(doc, k).ok());
    std::ofstream(dir / "afile") << "x";
    doc.export_path = (dir / "afile" / "x.glb").string();
    CHECK_FALSE(export_session(doc).ok());
    CHECK(doc.takes.unexported_count() == 1);
  }
  SECTION("puppet keys and a live take in one file, both exported") {
    TakeKey k;
    k.rotations.assign(rig->skeleton.joint_count(), Eigen::Quaterniond::Identity());
    for (int r : rig->skeleton.roots())
      k.root_translations.push_back(rig->skeleton.bind_local[r].translation);
    REQUIRE(set_key_at_cursor(doc, k).ok());
    REQUIRE(set_key_at_cursor(doc, k).ok());
    Recorder& rec = doc.takes.recorder();
    REQUIRE(rec.begin_take("live", TakeMode::kContinuous).ok());
    REQUIRE(rec.add_key(k).ok());
    k.time = 1.0;
    REQUIRE(rec.add_key(k).ok());
    rec.end_take();
    CHECK(doc.takes.unexported_count() == 2);
    auto r = export_session(doc);
    REQUIRE(r.ok());
    CHECK(r->message.find("exported 2 take(s)") == 0);
    CHECK(r->message.find((dir / "out/dragon-takes.glb").string()) != std::string::npos);
    CHECK(fs::exists(dir / "out/dragon-takes.glb"));
    CHECK(doc.takes.unexported_count() == 0);
    // An edit after the export is unsaved again.
    doc.keys.time = 3.0;
    REQUIRE(set_key_at_cursor(doc, k).ok());
    CHECK(doc.takes.unexported_count() == 1);
  }
}

// Defect 1: a second character inherited the Pose tab's time cursor, its message and its export path.
TEST_CASE("model: a second character's document keeps nothing of the first", "[app][model]") {
  const fs::path dir = test::scratch_dir("model_second");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  auto first = document_for(model_dragon(dir / "a/dragon.glb"), (dir / "a/dragon.glb").string());
  TakeKey k;
  k.rotations.assign(first->rig().skeleton.joint_count(), Eigen::Quaterniond::Identity());
  for (int r : first->rig().skeleton.roots())
    k.root_translations.push_back(first->rig().skeleton.bind_local[r].translation);
  first->keys.time = 0.92;
  REQUIRE(set_key_at_cursor(*first, k).ok());
  REQUIRE(export_session(*first).ok());
  first->message = "exported .../dragon-posed.glb";
  fs::copy_file(test::source_dir() / "assets/horse.glb", dir / "b/horse.glb");
  auto horse = io::import_gltf((dir / "b/horse.glb").string());
  REQUIRE(horse.ok());
  auto second =
      document_for(std::make_shared<const Rig>(std::move(horse.value())), (dir / "b/horse.glb").string());
  CHECK(second->keys.time == 0.0);
  CHECK(second->keys.take_id == -1);
  CHECK(second->message.empty());
  CHECK(second->takes.recorder().takes().empty());
  CHECK_FALSE(second->undo.can_undo());
  CHECK(second->export_path == (fs::weakly_canonical(dir) / "b/horse-takes.glb").string());
  CHECK(second->export_path != first->export_path);
  // The first key of the second character goes at 0 s.
  TakeKey hk;
  hk.rotations.assign(second->rig().skeleton.joint_count(), Eigen::Quaterniond::Identity());
  for (int r : second->rig().skeleton.roots())
    hk.root_translations.push_back(second->rig().skeleton.bind_local[r].translation);
  REQUIRE(set_key_at_cursor(*second, hk).ok());
  CHECK(edited_take(*second)->keys[0].time == 0.0);
}

// Defect 3 (second half): after a restart a take already exported came back from the journal as unsaved.
TEST_CASE("model: journal recovery: an exported take comes back exported, an unexported one unsaved",
          "[app][model]") {
  const fs::path dir = test::scratch_dir("model_recovery");
  auto rig = model_dragon(dir / "dragon.glb");
  TakeKey k;
  k.rotations.assign(rig->skeleton.joint_count(), Eigen::Quaterniond::Identity());
  for (int r : rig->skeleton.roots()) k.root_translations.push_back(rig->skeleton.bind_local[r].translation);
  // Values a 32-bit float does not hold exactly (the journal keeps floats): a puppet's pose is such.
  k.rotations[1] = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()));
  k.root_translations[0] += Eigen::Vector3d(0.1, 0.2, 0.3);
  {
    auto doc = document_for(rig, (dir / "dragon.glb").string());
    REQUIRE(set_key_at_cursor(*doc, k).ok());  // take 1: exported below
    REQUIRE(export_session(*doc).ok());
    doc->keys.take_id = -1;  // a second keyframe take, never exported
    REQUIRE(set_key_at_cursor(*doc, k).ok());
    CHECK(doc->takes.unexported_count() == 1);
  }  // quit or crash: the journal stays
  Report report;
  auto back = document_for(rig, (dir / "dragon.glb").string(), &report);
  REQUIRE(back->takes.recorder().takes().size() == 2);
  CHECK(back->takes.unexported_count() == 1);
  CHECK(report.message.find("recovered 2 take(s)") == 0);
  CHECK(report.message.find("(1 not exported)") != std::string::npos);
  CHECK(back->takes.exported(back->takes.recorder().takes()[0]));
  CHECK_FALSE(back->takes.exported(back->takes.recorder().takes()[1]));
  // Exported again: after the next restart nothing is offered as lost.
  REQUIRE(export_session(*back).ok());
  back.reset();
  Report again;
  auto third = document_for(rig, (dir / "dragon.glb").string(), &again);
  CHECK(third->takes.recorder().takes().size() == 2);
  CHECK(third->takes.unexported_count() == 0);
  CHECK(again.message.find("(all exported before)") != std::string::npos);
  // Discarded: nothing comes back, and no marks are left.
  REQUIRE(third->takes.discard().ok());
  CHECK_FALSE(fs::exists(export_marks_path(third->takes.journal_path())));
  auto fourth = document_for(rig, (dir / "dragon.glb").string());
  CHECK(fourth->takes.recorder().takes().empty());
}

// Defect 4: after Quit > Save, starting tangible again opened the bare dragon without its plan.
TEST_CASE("model: session restore opens the last project that still exists, else the demo", "[app][model]") {
  const fs::path dir = test::scratch_dir("model_restore");
  const std::string demo = "/demo/dragon.glb";
  const std::string project = (dir / "dragon.tangible.json").string();
  const std::string gone = (dir / "gone.tangible.json").string();
  CHECK(startup_file("", {}, demo) == demo);
  CHECK(startup_file("", {gone}, demo) == demo);  // no longer there
  std::ofstream(project) << "{}";
  CHECK(startup_file("", {project, "/demo/dragon.glb"}, demo) == project);
  CHECK(startup_file("", {gone, project}, demo) == project);
  CHECK(startup_file("given.glb", {project}, demo) == "given.glb");  // a file named on the command line wins
  CHECK(startup_file("", {dir.string()}, demo) == demo);             // a folder is not a file to open
}

// Defect 6: the plan's warning (rig.sha256 not the character's) reached nobody.
TEST_CASE("model: a plan whose rig checksum is not the character's opens with its warning", "[app][model]") {
  const fs::path dir = test::scratch_dir("model_plan_warning");
  auto rig = model_dragon(dir / "dragon.glb");
  fs::create_directories(dir / "plans");
  std::string text = model_read(test::source_dir() / "assets/plans/dragon-diy.plan.json");
  const std::string sha = "4eec38fd72938f0d3fe96596eb8cd722bb0e65587bf4e653f1d12376a864abec";
  const size_t at = text.find(sha);
  REQUIRE(at != std::string::npos);
  SECTION("the checksum matches: no warning") {
    std::ofstream(dir / "plans/dragon.plan.json") << text;
    auto p = load_plan_for(*rig, (dir / "plans/dragon.plan.json").string());
    REQUIRE(p.ok());
    CHECK(p->report.warnings.empty());
    CHECK(p->report.line() == "plan dragon.plan.json");
  }
  SECTION("a zeroed checksum: the warning names the plan file and the field") {
    text.replace(at, sha.size(), std::string(64, '0'));
    std::ofstream(dir / "plans/dragon.plan.json") << text;
    auto p = load_plan_for(*rig, (dir / "plans/dragon.plan.json").string());
    REQUIRE(p.ok());
    REQUIRE(p->report.warnings.size() == 1);
    CHECK(p->report.warnings[0].find((dir / "plans/dragon.plan.json").string() + ": rig.sha256") == 0);
    CHECK(p->report.line().find("; warning: " + (dir / "plans/dragon.plan.json").string()) !=
          std::string::npos);
  }
  SECTION("invalid: a plan for another skeleton") {
    std::ofstream(dir / "plans/dragon.plan.json") << text;
    fs::copy_file(test::source_dir() / "assets/face.glb", dir / "face.glb");
    auto face = io::import_gltf((dir / "face.glb").string());
    REQUIRE(face.ok());
    auto p = load_plan_for(face.value(), (dir / "plans/dragon.plan.json").string());
    REQUIRE_FALSE(p.ok());
    CHECK(p.error().find("joints this character does not have") != std::string::npos);
  }
}

TEST_CASE("model: a report's line is its message and its warnings, a failure its error", "[app][model]") {
  CHECK(Report{"opened x", {}}.line() == "opened x");
  CHECK(Report{"opened x", {"a: w1", "b: w2"}}.line() == "opened x; warning: a: w1; warning: b: w2");
  CHECK(Report{"", {"a: w1"}}.line() == "warning: a: w1");
  CHECK(outcome_line(ActionResult(Error{"f.glb: bad"})) == "f.glb: bad");
}
