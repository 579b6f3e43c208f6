#include "core/live/recorder.h"

#include <cmath>

#include "test_support.h"

using namespace tangible;

namespace {

TakeKey make_key(double time, int joints, int roots, double angle) {
  TakeKey k;
  k.time = time;
  k.rotations.assign(joints, Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())));
  k.root_translations.assign(roots, Eigen::Vector3d(angle, 0, 0));
  return k;
}

}  // namespace

TEST_CASE("recorder rejects invalid use", "[recorder]") {
  Recorder r(3, 1);
  CHECK_FALSE(r.add_key(make_key(0, 3, 1, 0)));  // no take
  REQUIRE(r.begin_take("a", TakeMode::kContinuous).ok());
  CHECK_FALSE(r.begin_take("b", TakeMode::kContinuous).ok());  // one at a time
  CHECK_FALSE(r.add_key(make_key(0, 2, 1, 0)));                // wrong joint count
  CHECK_FALSE(r.add_key(make_key(0, 3, 0, 0)));                // wrong root count
  CHECK_FALSE(r.add_key(make_key(-1, 3, 1, 0)));               // negative time
  CHECK_FALSE(r.add_key(make_key(NAN, 3, 1, 0)));
  REQUIRE(r.add_key(make_key(1.0, 3, 1, 0)));
  CHECK_FALSE(r.add_key(make_key(0.5, 3, 1, 0)));  // continuous: time order
  Pose p;
  p.local.resize(2);
  CHECK_FALSE(r.add_key(0, p, {0}));
  CHECK_FALSE(r.delete_key(0, 5));
  CHECK_FALSE(r.delete_key(42, 0));
  CHECK_FALSE(r.rename_take(0, ""));
  CHECK_FALSE(r.rename_take(42, "x"));
  CHECK_FALSE(r.delete_take(42));
}

TEST_CASE("continuous takes sample at most at the device rate", "[recorder]") {
  Recorder r(2, 1);
  r.min_interval = 0.02;
  REQUIRE(r.begin_take("walk", TakeMode::kContinuous).ok());
  for (int i = 0; i < 100; ++i) REQUIRE(r.add_key(make_key(i * 0.01, 2, 1, i * 0.01)));
  r.end_take();
  REQUIRE(r.takes().size() == 1);
  CHECK(r.takes()[0].keys.size() == 50);
  CHECK(r.takes()[0].name == "walk");
  CHECK_FALSE(r.recording());
}

TEST_CASE("keyframe takes insert and replace by time, delete key, rename, delete take", "[recorder]") {
  Recorder r(1, 1);
  auto id = r.begin_take("", TakeMode::kKeyframe);
  REQUIRE(id.ok());
  CHECK(r.find_take(*id)->name == "take1");
  REQUIRE(r.add_key(make_key(2.0, 1, 1, 0.2)));
  REQUIRE(r.add_key(make_key(0.0, 1, 1, 0.0)));
  REQUIRE(r.add_key(make_key(1.0, 1, 1, 0.1)));
  REQUIRE(r.add_key(make_key(1.0, 1, 1, 0.5)));  // replaces
  const Take& t = *r.find_take(*id);
  REQUIRE(t.keys.size() == 3);
  CHECK(t.keys[1].time == 1.0);
  CHECK(t.keys[1].root_translations[0].x() == 0.5);
  REQUIRE(r.delete_key(*id, 0));
  CHECK(r.find_take(*id)->keys.front().time == 1.0);
  REQUIRE(r.rename_take(*id, "jump"));
  CHECK(r.find_take(*id)->name == "jump");
  r.end_take();
  auto id2 = r.begin_take("second", TakeMode::kKeyframe);
  REQUIRE(id2.ok());
  CHECK(*id2 != *id);
  r.end_take();
  REQUIRE(r.delete_take(*id));
  CHECK(r.takes().size() == 1);
  CHECK(r.find_take(*id) == nullptr);
}

TEST_CASE("replaying the drained events rebuilds the takes", "[recorder]") {
  Recorder r(2, 1);
  std::vector<RecorderEvent> all;
  auto drain = [&] {
    for (auto& e : r.drain_events()) all.push_back(std::move(e));
  };
  REQUIRE(r.begin_take("a", TakeMode::kContinuous).ok());
  for (int i = 0; i < 10; ++i) REQUIRE(r.add_key(make_key(i * 0.1, 2, 1, i * 0.1)));
  drain();
  CHECK(all.size() == 2);  // begin + one batch of keys
  r.end_take();
  REQUIRE(r.begin_take("b", TakeMode::kKeyframe).ok());
  REQUIRE(r.add_key(make_key(3, 2, 1, 1)));
  REQUIRE(r.delete_key(0, 2));
  REQUIRE(r.rename_take(0, "a2"));
  drain();  // take b still open: a crash here

  Recorder back(2, 1);
  int skipped = -1;
  back.replay(all, &skipped);
  CHECK(skipped == 0);
  CHECK_FALSE(back.recording());
  REQUIRE(back.takes().size() == 2);
  CHECK(back.takes()[0].name == "a2");
  CHECK(back.takes()[0].keys.size() == 9);
  CHECK(back.takes()[1].keys.size() == 1);
  // a new take after recovery gets a fresh id
  auto id = back.begin_take("c", TakeMode::kKeyframe);
  REQUIRE(id.ok());
  CHECK(*id == 2);

  Recorder again(2, 1);
  again.replay(back.snapshot());
  REQUIRE(again.takes().size() == 3);
  CHECK(again.takes()[0].keys.size() == 9);

  Recorder wrong(3, 1);  // events of another skeleton do not apply
  wrong.replay(all, &skipped);
  CHECK(skipped > 0);
}

TEST_CASE("sample_take interpolates between keys and clamps at the ends", "[recorder]") {
  Take t;
  t.keys = {make_key(0, 1, 1, 0.0), make_key(1, 1, 1, 1.0)};
  std::vector<Eigen::Quaterniond> rot;
  std::vector<Eigen::Vector3d> tr;
  sample_take(t, 0.25, rot, tr);
  CHECK(quat_angle(rot[0], Eigen::Quaterniond(Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()))) < 1e-9);
  CHECK(tr[0].x() == Approx(0.25));
  sample_take(t, 5, rot, tr);
  CHECK(tr[0].x() == 1.0);
  sample_take(t, -1, rot, tr);
  CHECK(tr[0].x() == 0.0);
}

TEST_CASE("keys can be inserted into a finished keyframe take", "[recorder]") {
  Recorder r(1, 1);
  auto k = r.begin_take("k", TakeMode::kKeyframe);
  REQUIRE(k.ok());
  r.end_take();
  auto c = r.begin_take("c", TakeMode::kContinuous);
  REQUIRE(c.ok());
  r.end_take();
  CHECK_FALSE(r.insert_key(*c, make_key(0, 1, 1, 0)));  // not a keyframe take
  CHECK_FALSE(r.insert_key(42, make_key(0, 1, 1, 0)));  // no such take
  CHECK_FALSE(r.insert_key(*k, make_key(0, 2, 1, 0)));  // wrong size
  REQUIRE(r.insert_key(*k, make_key(1, 1, 1, 0.1)));
  REQUIRE(r.insert_key(*k, make_key(0.5, 1, 1, 0.05)));
  CHECK(r.find_take(*k)->keys.size() == 2);
  Recorder back(1, 1);
  back.replay(r.drain_events());
  CHECK(back.find_take(*k)->keys.size() == 2);
}

namespace {

// A channel key of `joints` (each rotated by `angle` about Z), with the roots' translations when `roots` > 0.
TakeKey channel_key(double time, std::vector<int> joints, int roots, double angle) {
  TakeKey k;
  k.time = time;
  k.partial = true;
  k.joints = std::move(joints);
  k.rotations.assign(k.joints.size(), Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())));
  k.root_translations.assign(roots, Eigen::Vector3d(angle, 0, 0));
  return k;
}

double z_angle(const Eigen::Quaterniond& q) { return 2 * std::atan2(q.z(), q.w()); }

}  // namespace

TEST_CASE("channel keys: invalid ones are rejected", "[recorder]") {
  Recorder r(3, 1);
  REQUIRE(r.begin_take("a", TakeMode::kContinuous).ok());
  CHECK_FALSE(r.add_key(channel_key(0, {}, 0, 0)));      // a key of no channel
  CHECK_FALSE(r.add_key(channel_key(0, {3}, 0, 0)));     // joint out of range
  CHECK_FALSE(r.add_key(channel_key(0, {-1}, 0, 0)));
  CHECK_FALSE(r.add_key(channel_key(0, {2, 1}, 0, 0)));  // not increasing
  CHECK_FALSE(r.add_key(channel_key(0, {1, 1}, 0, 0)));
  CHECK_FALSE(r.add_key(channel_key(0, {1}, 2, 0)));     // wrong root count
  TakeKey short_rotations = channel_key(0, {0, 1}, 0, 0);
  short_rotations.rotations.pop_back();
  CHECK_FALSE(r.add_key(short_rotations));
  TakeKey full_with_joints = make_key(0, 3, 1, 0);
  full_with_joints.joints = {0, 1, 2};  // a full key lists no joints
  CHECK_FALSE(r.add_key(full_with_joints));
  // Each channel in time order, channels independent of each other.
  REQUIRE(r.add_key(channel_key(0.10, {0}, 0, 0.1)));
  REQUIRE(r.add_key(channel_key(0.05, {1}, 0, 0.05)));  // joint 1's first key: earlier than joint 0's is fine
  CHECK_FALSE(r.add_key(channel_key(0.08, {0}, 0, 0)));  // joint 0 has a later key already
  REQUIRE(r.add_key(channel_key(0.02, {2}, 1, 0.02)));
  CHECK_FALSE(r.add_key(channel_key(0.01, {}, 1, 0)));  // the roots have a later key already
  CHECK(r.takes()[0].keys.size() == 3);
  for (size_t k = 1; k < r.takes()[0].keys.size(); ++k)
    CHECK(r.takes()[0].keys[k].time > r.takes()[0].keys[k - 1].time);
}

TEST_CASE("channel keys at one time merge, each channel plays back from its own keys", "[recorder]") {
  Recorder r(3, 1);
  REQUIRE(r.begin_take("a", TakeMode::kContinuous).ok());
  // Joint 0 at 0, 0.1, 0.2; joint 1 at 0.05 and 0.15; joint 2 and the root at 0 and 0.2 (same times as 0).
  REQUIRE(r.add_key(channel_key(0.0, {0}, 0, 0.0)));
  REQUIRE(r.add_key(channel_key(0.0, {2}, 1, 0.0)));  // merges with joint 0's key
  REQUIRE(r.add_key(channel_key(0.05, {1}, 0, 0.5)));
  REQUIRE(r.add_key(channel_key(0.1, {0}, 0, 0.1)));
  REQUIRE(r.add_key(channel_key(0.15, {1}, 0, 1.5)));
  REQUIRE(r.add_key(channel_key(0.2, {0, 2}, 1, 0.2)));
  r.end_take();
  const Take& t = r.takes()[0];
  REQUIRE(t.keys.size() == 5);
  CHECK(t.keys[0].joints == std::vector<int>{0, 2});
  CHECK(t.keys[0].has_roots());
  CHECK(channel_keys(t, 0) == std::vector<int>{0, 2, 4});
  CHECK(channel_keys(t, 1) == std::vector<int>{1, 3});
  CHECK(channel_keys(t, 2) == std::vector<int>{0, 4});
  CHECK(channel_keys(t, kRootChannel) == std::vector<int>{0, 4});
  CHECK(t.keys[1].rotation_of(0) == nullptr);
  CHECK(t.duration() == 0.2);

  std::vector<Eigen::Quaterniond> rot;
  std::vector<Eigen::Vector3d> tr;
  sample_take(t, 0.1, rot, tr);
  REQUIRE(rot.size() == 3);
  REQUIRE(tr.size() == 1);
  CHECK(z_angle(rot[0]) == Approx(0.1));
  CHECK(z_angle(rot[1]) == Approx(1.0));  // halfway between its keys at 0.05 (0.5) and 0.15 (1.5)
  CHECK(z_angle(rot[2]) == Approx(0.1));
  CHECK(tr[0].x() == Approx(0.1));
  sample_take(t, 0.0, rot, tr);
  CHECK(z_angle(rot[1]) == Approx(0.5));  // before its first key: clamped to it

  // A channel key at the time of a full key overwrites that channel only.
  Recorder k(3, 1);
  REQUIRE(k.begin_take("k", TakeMode::kKeyframe).ok());
  REQUIRE(k.add_key(make_key(1.0, 3, 1, 0.3)));
  REQUIRE(k.add_key(channel_key(1.0, {1}, 0, 0.7)));
  const TakeKey& merged = k.takes()[0].keys.at(0);
  CHECK_FALSE(merged.partial);
  CHECK(z_angle(merged.rotations[0]) == Approx(0.3));
  CHECK(z_angle(merged.rotations[1]) == Approx(0.7));

  // Replay and snapshot carry channel keys.
  Recorder back(3, 1);
  int skipped = -1;
  back.replay(r.snapshot(), &skipped);
  CHECK(skipped == 0);
  REQUIRE(back.takes().size() == 1);
  CHECK(channel_keys(back.takes()[0], 1) == std::vector<int>{1, 3});
}

TEST_CASE("morph weights: keys of the wrong size are rejected, the weights channel merges and plays back",
          "[recorder][morph]") {
  Recorder r(2, 1, 3);
  REQUIRE(r.begin_take("face", TakeMode::kContinuous).ok());
  TakeKey bad = make_key(0, 2, 1, 0);
  bad.weights = {0.1f, 0.2f};  // 2 of 3
  CHECK_FALSE(r.add_key(bad));
  bad.weights = {0.1f, NAN, 0.3f};
  CHECK_FALSE(r.add_key(bad));
  Pose p;
  p.local.resize(2);
  p.weights = {1.0f};  // a pose with the wrong number of weights
  CHECK_FALSE(r.add_key(0, p, {0}));

  // A full key from a pose keeps its weights; a weights-only channel key overwrites them at its time, and
  // a later one is interpolated to.
  p.weights = {0.0f, 0.5f, 1.0f};
  REQUIRE(r.add_key(0.0, p, {0}));
  TakeKey w;
  w.partial = true;
  w.time = 0.0;
  w.weights = {0.2f, 0.5f, 1.0f};
  REQUIRE(r.add_key(w));
  w.time = 1.0;
  w.weights = {1.0f, 0.0f, 1.0f};
  REQUIRE(r.add_key(w));
  w.time = 0.5;  // earlier than the weights channel's newest key
  CHECK_FALSE(r.add_key(w));
  r.end_take();
  const Take& t = r.takes().at(0);
  CHECK(t.morph_count == 3);
  REQUIRE(t.keys.size() == 2);
  CHECK(t.keys[0].weights == std::vector<float>{0.2f, 0.5f, 1.0f});
  CHECK(channel_keys(t, kWeightsChannel) == std::vector<int>{0, 1});
  CHECK(channel_keys(t, 0) == std::vector<int>{0});
  std::vector<Eigen::Quaterniond> rot;
  std::vector<Eigen::Vector3d> tr;
  std::vector<float> weights;
  sample_take(t, 0.25, rot, tr, &weights);
  REQUIRE(weights.size() == 3);
  CHECK(weights[0] == Approx(0.4));
  CHECK(weights[1] == Approx(0.375));
  CHECK(weights[2] == Approx(1.0));
  sample_take(t, 7.0, rot, tr, &weights);  // clamped to the channel's last key
  CHECK(weights[0] == Approx(1.0));

  // Without a morph count, keys with weights do not fit; a pose's weights are ignored.
  Recorder plain(2, 1);
  REQUIRE(plain.begin_take("x", TakeMode::kKeyframe).ok());
  CHECK_FALSE(plain.add_key(w));
  REQUIRE(plain.add_key(0.0, p, {0}));
  CHECK(plain.takes()[0].keys[0].weights.empty());
}
