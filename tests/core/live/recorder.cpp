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
