#include "io/take_journal.h"

#include <algorithm>
#include <cstring>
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

TEST_CASE("take journal: channel keys round-trip, version 2 journals still read", "[take_journal]") {
  // A version 2 record (full keys only, no flags byte), written as the old format did, with a bad one after.
  auto crc32 = [](const std::vector<uint8_t>& b) {
    uint32_t c = 0xFFFFFFFFu;
    for (uint8_t x : b) {
      c ^= x;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
  };
  auto put = [](std::vector<uint8_t>& b, auto v) {
    uint8_t raw[sizeof v];
    std::memcpy(raw, &v, sizeof v);
    b.insert(b.end(), raw, raw + sizeof v);
  };
  std::vector<uint8_t> v2 = {'T', 'G', 'J', '1'};
  put(v2, uint32_t{2});
  put(v2, uint32_t{2});  // joints
  put(v2, uint32_t{1});  // roots
  auto record = [&](std::vector<uint8_t> payload) {
    put(v2, static_cast<uint32_t>(payload.size()));
    put(v2, crc32(payload));
    v2.insert(v2.end(), payload.begin(), payload.end());
  };
  std::vector<uint8_t> begin;
  put(begin, uint8_t{1});   // kBeginTake
  put(begin, int32_t{0});   // take
  put(begin, uint8_t{1});   // continuous
  put(begin, int32_t{-1});  // key
  put(begin, uint32_t{1});
  begin.push_back('a');
  put(begin, uint32_t{0});
  record(begin);
  std::vector<uint8_t> keys;
  put(keys, uint8_t{2});  // kKeys
  put(keys, int32_t{0});
  put(keys, uint8_t{1});
  put(keys, int32_t{-1});
  put(keys, uint32_t{0});
  put(keys, uint32_t{1});  // one key
  put(keys, 0.5);
  for (int j = 0; j < 2; ++j)
    for (float c : {0.0f, 0.0f, 0.0f, 1.0f}) put(keys, c);
  for (float c : {1.0f, 2.0f, 3.0f}) put(keys, c);
  record(keys);
  auto old = io::parse_take_journal(v2.data(), v2.size(), "v2.tgj");
  REQUIRE(old.ok());
  REQUIRE(old->events.size() == 2);
  CHECK(old->dropped_tail_bytes == 0);
  REQUIRE(old->events[1].keys.size() == 1);
  CHECK_FALSE(old->events[1].keys[0].partial);
  CHECK(old->events[1].keys[0].root_translations.at(0).z() == 3.0);

  // Channel keys, with and without the roots, next to a full key.
  const std::string path = (test::scratch_dir("journal4") / "j.tgj").string();
  Recorder rec(4, 1);
  REQUIRE(rec.begin_take("c", TakeMode::kContinuous).ok());
  TakeKey a;
  a.time = 0.01;
  a.partial = true;
  a.joints = {1, 3};
  a.rotations = {Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())),
                 Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()))};
  REQUIRE(rec.add_key(a));
  TakeKey b = a;
  b.time = 0.02;
  b.joints = {0};
  b.rotations.resize(1);
  b.root_translations = {Eigen::Vector3d(1, 2, 3)};
  REQUIRE(rec.add_key(b));
  REQUIRE(rec.add_key(make_key(0.05, 4, 1, 0.2)));
  auto w = io::TakeJournalWriter::create(path, 4, 1, rec.drain_events());
  REQUIRE(w.ok());
  auto back = io::read_take_journal(path);
  REQUIRE(back.ok());
  CHECK(back->dropped_tail_bytes == 0);
  Recorder re(4, 1);
  int skipped = -1;
  re.replay(back->events, &skipped);
  CHECK(skipped == 0);
  REQUIRE(re.takes().size() == 1);
  const Take& t = re.takes()[0];
  REQUIRE(t.keys.size() == 3);
  CHECK(t.keys[0].partial);
  CHECK(t.keys[0].joints == std::vector<int>{1, 3});
  CHECK(t.keys[0].root_translations.empty());
  CHECK(quat_angle(*t.keys[0].rotation_of(3), a.rotations[1]) < 1e-6);
  CHECK(t.keys[1].joints == std::vector<int>{0});
  CHECK(t.keys[1].root_translations.at(0).y() == 2.0);
  CHECK_FALSE(t.keys[2].partial);
  CHECK(t.keys[2].rotations.size() == 4);

  // A channel key whose joint list is out of order or range ends the readable part of the journal.
  std::vector<uint8_t> bytes = read_bytes(path);
  std::vector<uint8_t> joint_list = {1, 0, 0, 0, 3, 0, 0, 0};  // joints 1, 3 as u32
  auto at = std::search(bytes.begin(), bytes.end(), joint_list.begin(), joint_list.end());
  REQUIRE(at != bytes.end());
  at[4] = 9;  // joint 9 of 4, under a CRC that matches: the decoder itself refuses it
  uint32_t first = 0;
  std::memcpy(&first, bytes.data() + 16, 4);
  const size_t second = 16 + 8 + first;
  uint32_t len = 0;
  std::memcpy(&len, bytes.data() + second, 4);
  const uint32_t crc = crc32(std::vector<uint8_t>(bytes.begin() + second + 8, bytes.begin() + second + 8 + len));
  std::memcpy(bytes.data() + second + 4, &crc, 4);
  auto damaged = io::parse_take_journal(bytes.data(), bytes.size(), path);
  REQUIRE(damaged.ok());
  CHECK(damaged->events.size() == 1);  // the take's start only
  CHECK(damaged->dropped_tail_bytes > 0);
}

TEST_CASE("take journal: morph weights round-trip in full and channel keys", "[take_journal][morph]") {
  const std::string path = (test::scratch_dir("journal_weights") / "j.tgj").string();
  Recorder rec(2, 1, 2);
  REQUIRE(rec.begin_take("face", TakeMode::kContinuous).ok());
  TakeKey full = make_key(0.0, 2, 1, 0.1);
  full.weights = {0.25f, 0.75f};
  REQUIRE(rec.add_key(full));
  TakeKey only;
  only.partial = true;
  only.time = 0.02;
  only.weights = {1.0f, 0.0f};
  REQUIRE(rec.add_key(only));
  auto w = io::TakeJournalWriter::create(path, 2, 1, rec.drain_events());
  REQUIRE(w.ok());
  auto back = io::read_take_journal(path);
  REQUIRE(back.ok());
  Recorder re(2, 1, 2);
  int skipped = -1;
  re.replay(back->events, &skipped);
  CHECK(skipped == 0);
  REQUIRE(re.takes().size() == 1);
  const Take& t = re.takes()[0];
  REQUIRE(t.keys.size() == 2);
  CHECK(t.keys[0].weights == std::vector<float>{0.25f, 0.75f});
  CHECK_FALSE(t.keys[0].partial);
  CHECK(t.keys[1].partial);
  CHECK(t.keys[1].joints.empty());
  CHECK_FALSE(t.keys[1].has_roots());
  CHECK(t.keys[1].weights == std::vector<float>{1.0f, 0.0f});
  // A recorder of another morph count skips those keys instead of misreading them.
  Recorder other(2, 1, 3);
  other.replay(back->events, &skipped);
  CHECK(skipped == 1);
}
