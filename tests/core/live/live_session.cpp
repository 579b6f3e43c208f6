#include "core/live/live_session.h"

#include "pose_space_fixture.h"
#include "test_support.h"

using namespace tangible;

namespace {

// A 12-joint rig driven by a chain of 3 joint parts (ids 11, 12, 13) plugged one into the next.
struct SessionFixture {
  test::PoseSpaceFixture ps = test::make_pose_space_fixture(12, 3, 6, 5);
  std::vector<PhysicalPart> tree() const {
    std::vector<PhysicalPart> parts;
    for (int k = 0; k < 3; ++k)
      parts.push_back({uint32_t(11 + k), true, PartKind::kJoint, -1, uint32_t(k ? 10 + k : 0), 0});
    return parts;
  }
  // Every part's DATA number `seq`, arrived at `time`.
  DeviceFrame frame(double time, uint16_t seq, int silent_part = -1) const {
    DeviceFrame f;
    f.time = time;
    f.connected = true;
    f.parts = tree();
    for (int k = 0; k < 3; ++k)
      if (k != silent_part) f.samples.push_back({uint32_t(11 + k), seq, time, {0.1 * seq, 0, 0, 0}});
    return f;
  }
};

}  // namespace

TEST_CASE("live session: no take while unbound, nor with a plan without joints", "[live_session]") {
  SessionFixture f;
  Recorder wrong(3, 1);
  CHECK_FALSE(LiveSession::create(f.ps.rig, f.ps.plan, wrong).ok());
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  CHECK_FALSE(live.begin_take("t", 0.0).ok());  // nothing plugged
  DeviceFrame partial = f.frame(0.0, 1);
  partial.parts.pop_back();
  live.step(partial, DeviceCalibration{});
  CHECK_FALSE(live.bound());
  CHECK_FALSE(live.begin_take("t", 0.0).ok());
  CHECK_FALSE(live.recorder().recording());

  Plan splitters_only = f.ps.plan;
  for (PlanPart& p : splitters_only.parts) p.kind = PartKind::kSplitter;
  splitters_only.samples.clear();
  auto none = LiveSession::create(f.ps.rig, splitters_only, rec);
  if (none.ok()) CHECK_FALSE((*none)->begin_take("t", 0.0, true).ok());
}

TEST_CASE("live session: binds on topology change only, keys only from new DATA", "[live_session]") {
  SessionFixture f;
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  const DeviceCalibration cal;
  live.step(f.frame(0.0, 1), cal);
  REQUIRE(live.bound());
  REQUIRE(live.begin_take("t", 0.0).ok());
  uint16_t seq = 1;
  double t = 0.0;
  for (int k = 0; k < 20; ++k) {
    t += 0.005;
    if (k % 4 == 3) ++seq;  // a new DATA every 4 polls (20 ms)
    live.step(f.frame(t, seq), cal);
  }
  CHECK(live.rebinds() == 1);  // the same tree every frame
  const size_t keys = live.recorder().takes().back().keys.size();
  CHECK(keys == 5);  // seq 2..6: repeated values never make keys
  // One part silent for 200 ms: no keys (its value would be stale), then a gap naming it.
  for (int k = 0; k < 40; ++k) {
    t += 0.005;
    if (k % 4 == 3) ++seq;
    live.step(f.frame(t, seq, 1), cal);
  }
  CHECK(live.recorder().takes().back().keys.size() == keys);
  for (int k = 0; k < 8; ++k) {
    t += 0.005;
    if (k % 4 == 3) ++seq;
    live.step(f.frame(t, seq), cal);
  }
  REQUIRE(live.end_take(t).ok());
  const Take& take = live.recorder().takes().back();
  CHECK(take.keys.size() > keys);
  REQUIRE(take.gaps.size() == 1);
  CHECK(take.gaps[0].end - take.gaps[0].start > 0.19);
  REQUIRE(take.gaps[0].parts.size() == 1);
  CHECK(take.gaps[0].parts[0] == f.ps.plan.parts[1].label);
  for (size_t k = 1; k < take.keys.size(); ++k) CHECK(take.keys[k].time > take.keys[k - 1].time);
  // Unplugging the last part changes the tree: one more binding, unbound.
  DeviceFrame unplugged = f.frame(t + 0.005, seq);
  unplugged.parts.pop_back();
  live.step(unplugged, cal);
  CHECK(live.rebinds() == 2);
  CHECK_FALSE(live.bound());
}

TEST_CASE("live session: journal sink gets the events at the journal period", "[live_session]") {
  SessionFixture f;
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  int flushes = 0;
  size_t events = 0;
  live.journal_sink = [&](std::vector<RecorderEvent> e) -> Status {
    ++flushes;
    events += e.size();
    return {};
  };
  live.step(f.frame(0.0, 1), DeviceCalibration{});
  REQUIRE(live.begin_take("t", 0.0).ok());
  double t = 0;
  for (uint16_t seq = 2; seq < 52; ++seq) live.step(f.frame(t += 0.02, seq), DeviceCalibration{});  // 1 s
  CHECK(flushes >= 3);
  CHECK(flushes <= 5);
  REQUIRE(live.end_take(t).ok());
  CHECK_FALSE(live.recorder().has_pending_events());
  CHECK(events >= 3);
}
