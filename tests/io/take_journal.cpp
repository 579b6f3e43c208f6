#include "io/take_journal.h"

#include <fstream>
#include <random>

#include "test_support.h"

using namespace tangible;

namespace {

TakeKey make_key(double time, int joints, int roots, double angle) {
  TakeKey k;
  k.time = time;
  k.rotations.assign(joints, Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY())));
  k.root_translations.assign(roots, Eigen::Vector3d(0, angle, 1));
  return k;
}

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("take journal rejects what is not a journal", "[take_journal]") {
  const uint8_t junk[20] = {'T', 'G', 'J', '2'};
  CHECK_FALSE(io::parse_take_journal(junk, 0, "x").ok());
  CHECK_FALSE(io::parse_take_journal(junk, sizeof junk, "x").ok());
  const uint8_t zero_joints[16] = {'T', 'G', 'J', '1', 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  auto r = io::parse_take_journal(zero_joints, 16, "x.tgj");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("x.tgj") != std::string::npos);
  CHECK_FALSE(io::read_take_journal("/nonexistent/journal").ok());
  CHECK_FALSE(io::TakeJournalWriter::create("/nonexistent/dir/j", 3, 1).ok());
  CHECK_FALSE(io::TakeJournalWriter::create((test::scratch_dir("journal0") / "j").string(), 0, 0).ok());
}

TEST_CASE("take journal round-trips and survives a torn tail", "[take_journal]") {
  const std::string path = (test::scratch_dir("journal1") / "session.tgj").string();
  Recorder rec(4, 1);
  auto w = io::TakeJournalWriter::create(path, 4, 1);
  REQUIRE(w.ok());
  REQUIRE(rec.begin_take("run", TakeMode::kContinuous).ok());
  for (int i = 0; i < 30; ++i) {
    REQUIRE(rec.add_key(make_key(i * 0.02, 4, 1, i * 0.01)));
    if (i % 10 == 9) REQUIRE(w->append(rec.drain_events()));
  }
  REQUIRE(rec.rename_take(0, "run fast"));
  REQUIRE(w->append(rec.drain_events()));

  auto back = io::read_take_journal(path);
  REQUIRE(back.ok());
  CHECK(back->dropped_tail_bytes == 0);
  CHECK(back->joint_count == 4);
  Recorder re(4, 1);
  re.replay(back->events);
  REQUIRE(re.takes().size() == 1);
  CHECK(re.takes()[0].name == "run fast");
  REQUIRE(re.takes()[0].keys.size() == 30);
  CHECK(re.takes()[0].keys[29].time == 29 * 0.02);
  CHECK(quat_angle(re.takes()[0].keys[29].rotations[3], rec.takes()[0].keys[29].rotations[3]) < 1e-6);

  // Every truncation keeps all whole records before the cut.
  const std::vector<uint8_t> bytes = read_bytes(path);
  size_t last_events = 0;
  for (size_t cut = 16; cut <= bytes.size(); ++cut) {
    auto part = io::parse_take_journal(bytes.data(), cut, path);
    REQUIRE(part.ok());
    CHECK(part->valid_bytes + part->dropped_tail_bytes == cut);
    CHECK(part->events.size() >= last_events);
    last_events = part->events.size();
  }
  CHECK(last_events == back->events.size());
}

TEST_CASE("take journal parser is safe on damaged bytes", "[take_journal]") {
  Recorder rec(3, 2);
  REQUIRE(rec.begin_take("t", TakeMode::kKeyframe).ok());
  for (int i = 0; i < 5; ++i) REQUIRE(rec.add_key(make_key(i, 3, 2, i)));
  const std::string path = (test::scratch_dir("journal2") / "j.tgj").string();
  auto w = io::TakeJournalWriter::create(path, 3, 2, rec.drain_events());
  REQUIRE(w.ok());
  const std::vector<uint8_t> good = read_bytes(path);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> b = good;
    const int flips = 1 + trial % 4;
    for (int f = 0; f < flips; ++f) b[16 + rng() % (b.size() - 16)] ^= static_cast<uint8_t>(1 + rng() % 255);
    auto r = io::parse_take_journal(b.data(), b.size(), "fuzz");
    REQUIRE(r.ok());  // the header is intact: only records can be lost
    Recorder re(3, 2);
    re.replay(r->events);  // whatever was accepted must replay without harm
    CHECK(r->events.size() <= 2);
  }
}

TEST_CASE("a new journal replaces the old one atomically with the recovered takes", "[take_journal]") {
  const std::string path = (test::scratch_dir("journal3") / "j.tgj").string();
  Recorder rec(2, 1);
  REQUIRE(rec.begin_take("a", TakeMode::kContinuous).ok());
  REQUIRE(rec.add_key(make_key(0, 2, 1, 0)));
  REQUIRE(rec.add_key(make_key(0.5, 2, 1, 0.5)));
  { REQUIRE(io::TakeJournalWriter::create(path, 2, 1, rec.drain_events()).ok()); }
  auto got = io::read_take_journal(path);
  REQUIRE(got.ok());
  Recorder re(2, 1);
  re.replay(got->events);
  auto w = io::TakeJournalWriter::create(path, 2, 1, re.snapshot());
  REQUIRE(w.ok());
  REQUIRE(re.begin_take("b", TakeMode::kKeyframe).ok());
  REQUIRE(re.add_key(make_key(1, 2, 1, 1)));
  REQUIRE(w->append(re.drain_events()));
  auto again = io::read_take_journal(path);
  REQUIRE(again.ok());
  Recorder re2(2, 1);
  re2.replay(again->events);
  REQUIRE(re2.takes().size() == 2);
  CHECK(re2.takes()[0].keys.size() == 2);
  CHECK(re2.takes()[1].name == "b");
}
