#include "core/live/live_session.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <optional>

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

TEST_CASE("live session: binds on topology change only, each bone keyed at its own part's new DATA",
          "[live_session]") {
  SessionFixture f;
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  const DeviceCalibration cal;
  const std::vector<int>& bones = live.live().retarget().bones;  // part k drives bones[k]
  REQUIRE(bones.size() == 3);
  // A bone no part drives (filled from the sample poses).
  int filled = 0;
  while (std::find(bones.begin(), bones.end(), filled) != bones.end()) ++filled;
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
  auto keys_of = [&](int joint) { return channel_keys(live.recorder().takes().back(), joint).size(); };
  for (int p = 0; p < 3; ++p) {
    CHECK(keys_of(bones[p]) == 5);  // seq 2..6: repeated values never make keys
    CHECK(live.part_keys()[p] == 5);
    CHECK(live.last_key_sequences()[p] == 6);
  }
  // Each key of a part is its sample: the bone's rotation from that message's angles (0.1 * seq), the one
  // the live pose gives the bone for them.
  {
    const Take& take = live.recorder().takes().back();
    const std::vector<int> k1 = channel_keys(take, bones[1]);
    for (size_t i = 0; i < k1.size(); ++i) {
      std::vector<JointAngles> angles(3, JointAngles{0.1 * (2 + i), 0, 0, 0});
      LivePose pose = live.live();
      pose.update_from_angles(angles);
      CHECK(quat_angle(*take.keys[k1[i]].rotation_of(bones[1]), pose.pose().local[bones[1]].rotation) < 1e-9);
    }
  }
  const size_t filled_before = keys_of(filled);
  CHECK(filled_before >= 4);  // every frame period, up to the parts' newest samples
  // One part silent for 200 ms: its bone gets no key (its value would be stale), the others go on; the
  // filled bones get none across the silence; then a gap naming it.
  for (int k = 0; k < 40; ++k) {
    t += 0.005;
    if (k % 4 == 3) ++seq;
    live.step(f.frame(t, seq, 1), cal);
  }
  CHECK(keys_of(bones[1]) == 5);
  CHECK(keys_of(bones[0]) == 15);
  CHECK(keys_of(bones[2]) == 15);
  CHECK(keys_of(filled) <= filled_before + 1);
  for (int k = 0; k < 8; ++k) {
    t += 0.005;
    if (k % 4 == 3) ++seq;
    live.step(f.frame(t, seq), cal);
  }
  REQUIRE(live.end_take(t).ok());
  const Take& take = live.recorder().takes().back();
  CHECK(keys_of(bones[1]) == 8);  // its newest message at once (seq 16), then 17 and 18
  CHECK(keys_of(bones[0]) == 17);
  REQUIRE(take.gaps.size() == 1);
  CHECK(take.gaps[0].end - take.gaps[0].start > 0.19);
  REQUIRE(take.gaps[0].parts.size() == 1);
  CHECK(take.gaps[0].parts[0] == f.ps.plan.parts[1].label);
  for (size_t k = 1; k < take.keys.size(); ++k) CHECK(take.keys[k].time > take.keys[k - 1].time);
  for (int k : channel_keys(take, filled))  // no filled key inside the silence
    CHECK_FALSE((take.keys[k].time > take.gaps[0].start + 0.03 && take.keys[k].time < take.gaps[0].end - 0.03));
  // Unplugging the last part changes the tree: one more binding, unbound.
  DeviceFrame unplugged = f.frame(t + 0.005, seq);
  unplugged.parts.pop_back();
  live.step(unplugged, cal);
  CHECK(live.rebinds() == 2);
  CHECK_FALSE(live.bound());
}

TEST_CASE("live session: unsynchronised parts key their bones at their own sample times", "[live_session]") {
  SessionFixture f;
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  const DeviceCalibration cal;
  const std::vector<int>& bones = live.live().retarget().bones;
  // Part k's DATA arrives k polls after part 0's; each message carries its own number. The take starts at
  // poll 8 (0.04 s).
  DeviceFrame frame = f.frame(0.0, 0);
  for (PartSample& p : frame.samples) p.arrival = -1;  // nothing arrived yet
  std::array<uint16_t, 3> seq{0, 0, 0};
  double t = 0.0;
  for (int poll = 0; poll <= 200; ++poll) {  // 1 s
    t = 0.005 * poll;
    for (int k = 0; k < 3; ++k)
      if ((poll - k) % 4 == 0 && poll >= k) {
        ++seq[k];
        frame.samples[k] = {uint32_t(11 + k), seq[k], t, {0.01 * seq[k], 0, 0, 0}};
      }
    frame.time = t;
    live.step(frame, cal);
    if (poll == 8) REQUIRE(live.begin_take("t", t).ok());
  }
  REQUIRE(live.end_take(t).ok());
  const Take& take = live.recorder().takes().back();
  CHECK(take.gaps.empty());
  for (int k = 0; k < 3; ++k) {
    const std::vector<int> keys = channel_keys(take, bones[k]);
    CHECK(keys.size() == live.part_keys()[k]);
    CHECK(keys.size() >= 47);
    for (size_t i = 0; i < keys.size(); ++i) {  // a distinct sample each, 20 ms apart, k polls late
      if (i > 0) CHECK(take.keys[keys[i]].time - take.keys[keys[i - 1]].time == Approx(0.02).margin(1e-9));
      const double arrival = take.keys[keys[i]].time + 0.04 + 0.0025;  // take start, half a poll latency
      CHECK(std::remainder(arrival - 0.005 * k, 0.02) == Approx(0).margin(1e-9));
    }
  }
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

namespace {

// One joint part's messages as the host decoder sees them: message k (sequence number k) is sent at
// k * period and arrives then unless lost(k). Joints only send DATA here (TYPE shares the counter on the
// real firmware; it only adds to both counts).
struct DecodedLink {
  double period = 0.02;
  std::function<bool(int)> lost = [](int) { return false; };
  // The part's PartSample at host time `now`: its newest arrived message and the decoder's counts (a loss
  // is known once a later message arrived, by the gap in the sequence numbers).
  std::optional<PartSample> at(uint32_t id, double now) const {
    std::optional<PartSample> s;
    int last_arrived = -1;
    uint64_t arrived = 0, gap = 0;
    for (int k = 0; k * period <= now + 1e-9; ++k) {
      if (lost(k)) continue;
      if (last_arrived >= 0) gap += static_cast<uint64_t>(k - last_arrived - 1);
      last_arrived = k;
      ++arrived;
    }
    if (last_arrived < 0) return s;
    s = PartSample{.id = id,
                   .data_seq = static_cast<uint16_t>(last_arrived),
                   .arrival = last_arrived * period,
                   .sensor_angles = {0.01 * last_arrived, 0, 0, 0},
                   .messages = arrived,
                   .lost = gap};
    return s;
  }
};

// A consumer that steps the session every `step` seconds up to `until` (skipping the samples in between).
LinkQuality poll(LiveSession& live, const SessionFixture& f, const DecodedLink& link, double step, double until,
                 double from = 0.0) {
  for (double t = from; t <= until + 1e-9; t += step) {
    DeviceFrame fr;
    fr.time = t;
    fr.connected = true;
    fr.parts = f.tree();
    for (int k = 0; k < 3; ++k)
      if (auto s = link.at(uint32_t(11 + k), t)) fr.samples.push_back(*s);
    live.step(fr, DeviceCalibration{});
  }
  return live.link_quality();
}

}  // namespace

TEST_CASE("live session: link quality counts the messages the link lost, not the samples skipped",
          "[live_session][link_quality]") {
  SessionFixture f;
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  DecodedLink clean;

  SECTION("nothing counted while unbound or before any message") {
    auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
    REQUIRE(s.ok());
    DeviceFrame partial = f.frame(0.0, 1);
    partial.parts.pop_back();
    partial.samples[0].messages = 100;
    partial.samples[0].lost = 50;
    (*s)->step(partial, DeviceCalibration{});
    CHECK((*s)->link_quality().received == 0);
    CHECK((*s)->link_quality().lost == 0);
    CHECK((*s)->link_quality().received_fraction() == 1.0);
  }
  SECTION("counts from before the session first saw a part are not its losses") {
    auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
    REQUIRE(s.ok());
    DecodedLink early_loss;  // 10 messages lost before the session starts looking at 1 s
    early_loss.lost = [](int k) { return k >= 10 && k < 20; };
    const LinkQuality q = poll(**s, f, early_loss, 0.07, 3.0, 1.0);
    CHECK(q.lost == 0);
    CHECK(q.received > 0);
  }
  SECTION("counts that go backwards (decoder reset, a new connection) restart, without wrapping") {
    auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
    REQUIRE(s.ok());
    DeviceFrame a = f.frame(0.0, 5);
    for (PartSample& p : a.samples) p.messages = 1000, p.lost = 10;
    (*s)->step(a, DeviceCalibration{});
    DeviceFrame b = f.frame(0.02, 1);
    for (PartSample& p : b.samples) p.messages = 1, p.lost = 0;
    (*s)->step(b, DeviceCalibration{});
    DeviceFrame c = f.frame(0.04, 3);
    for (PartSample& p : c.samples) p.messages = 2, p.lost = 1;
    (*s)->step(c, DeviceCalibration{});
    CHECK((*s)->link_quality().received == 3);  // one more message of each of the 3 parts
    CHECK((*s)->link_quality().lost == 3);
  }
  SECTION("a consumer slower than the device: ~100% on a clean link") {
    auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
    REQUIRE(s.ok());
    const LinkQuality q = poll(**s, f, clean, 0.07, 5.0);  // ~14 frames/s, the device sends at 50/s
    CHECK(q.samples < q.received / 2);                      // most samples were skipped...
    CHECK(q.received > 3 * 200);
    CHECK(q.lost == 0);
    CHECK(q.received_fraction() == 1.0);  // ...and none of them counts as missed
  }
  SECTION("a consumer slower than the device: the loss of a lossy link") {
    auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
    REQUIRE(s.ok());
    DecodedLink lossy;  // 1 message in 25 lost: 96% received
    lossy.lost = [](int k) { return k % 25 == 7; };
    const LinkQuality q = poll(**s, f, lossy, 0.07, 10.0);
    CHECK(q.lost > 3 * 15);
    CHECK(q.received_fraction() == Approx(0.96).margin(0.003));
    // The same link stepped at every poll gives the same figure.
    Recorder rec2 = Recorder::for_skeleton(f.ps.rig.skeleton);
    auto every = LiveSession::create(f.ps.rig, f.ps.plan, rec2);
    REQUIRE(every.ok());
    const LinkQuality qe = poll(**every, f, lossy, 0.005, 10.0);
    CHECK(qe.received_fraction() == Approx(q.received_fraction()).margin(0.003));
  }
}

TEST_CASE("live session: a free joint beside the plan drives blend shapes and the take keys them",
          "[live_session][morph]") {
  SessionFixture f;
  // Three blend shapes on no vertices: the weights are what is checked here, not the mesh.
  MorphGroup g;
  g.name = "face";
  g.targets.resize(3);
  g.default_weights = {0.0f, 0.25f, 0.0f};
  f.ps.rig.mesh.morphs = {g};
  MorphMapping mapping;
  mapping.sources = {{MorphSourceKind::kFreeJoint, 0}};
  mapping.rows = {{0, MorphAngle::kTwist1, 0, 0.0, 1.0}, {0, MorphAngle::kTwist1, 2, 0.0, -0.5}};
  // Part 20 plugged into the last plan joint (13); it reports twist1 = 0.05 seq.
  auto frame = [&](double time, uint16_t seq) {
    DeviceFrame d = f.frame(time, seq);
    d.parts.push_back({20, true, PartKind::kJoint, -1, 13, 0});
    d.samples.push_back({20, seq, time, {0.05 * seq, 0, 0, 0}});
    return d;
  };
  const DeviceCalibration cal;

  Recorder wrong(f.ps.rig.skeleton.joint_count(), static_cast<int>(f.ps.rig.skeleton.roots().size()), 2);
  CHECK_FALSE(LiveSession::create(f.ps.rig, f.ps.plan, wrong).ok());  // 2 weights for 3 channels
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton, 3);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  MorphMapping bad = mapping;
  bad.rows[0].channel = 3;
  CHECK_FALSE(live.set_morph_mapping(&bad));

  // Without a mapping the extra joint is a difference; with it, a free joint.
  live.step(frame(0.0, 1), cal);
  CHECK_FALSE(live.bound());
  CHECK(live.weights() == std::vector<float>{0.0f, 0.25f, 0.0f});
  REQUIRE(live.set_morph_mapping(&mapping));
  live.step(frame(0.02, 2), cal);
  REQUIRE(live.bound());
  CHECK(live.binding().free_joints == std::vector<uint32_t>{20});
  CHECK(live.weights()[0] == Approx(0.1));
  CHECK(live.weights()[1] == Approx(0.25));  // undriven: its default
  CHECK(live.weights()[2] == Approx(0.0));   // 0.1 / -0.5 < 0: clamped

  REQUIRE(live.begin_take("face", 0.02).ok());
  for (uint16_t seq = 3; seq <= 12; ++seq) live.step(frame(0.02 * (seq - 1), seq), cal);
  // The same sample again adds nothing, nor do new samples of the plan's parts alone (the mapping does not
  // read them: a weights key is a genuine sample of its source).
  live.step(frame(0.23, 12), cal);
  for (uint16_t seq = 13; seq <= 15; ++seq) {
    DeviceFrame d = frame(0.02 * (seq - 1), seq);
    d.samples.back().data_seq = 12;
    live.step(d, cal);
  }
  REQUIRE(live.end_take(0.30));
  INFO(live.last_error());
  CHECK(live.last_error().empty());
  const Take& take = rec.takes().at(0);
  const std::vector<int> keyed = channel_keys(take, kWeightsChannel);
  REQUIRE(keyed.size() == 10);  // one per genuine sample of the free joint
  for (size_t i = 0; i < keyed.size(); ++i) {
    const TakeKey& k = take.keys[keyed[i]];
    REQUIRE(k.weights.size() == 3);
    CHECK(k.weights[0] == Approx(0.05 * (3 + i)).margin(1e-6));
    CHECK(k.weights[1] == Approx(0.25));
    if (i > 0) CHECK(k.time > take.keys[keyed[i - 1]].time);
  }
  CHECK(live.weights()[0] == Approx(0.6));
}

TEST_CASE("live session: with no plan (blend shapes only), a joint at the host is a free joint and records",
          "[live_session][morph]") {
  SessionFixture f;
  MorphGroup g;
  g.name = "cube";
  g.targets.resize(2);
  g.default_weights = {0.0f, 0.0f};
  f.ps.rig.mesh.morphs = {g};
  MorphMapping mapping = default_morph_mapping(2, {MorphSourceKind::kFreeJoint, 0});
  const Plan none;  // nothing to reduce: no parts
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton, 2);
  auto s = LiveSession::create(f.ps.rig, none, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  auto frame = [](double time, uint16_t seq, double bend_a) {
    DeviceFrame d;
    d.time = time;
    d.connected = true;
    d.parts = {{70, true, PartKind::kJoint, -1, 0, 0}};
    d.samples = {{70, seq, time, {0, bend_a, 0, 0}}};
    return d;
  };
  const DeviceCalibration cal;
  live.step(frame(0.0, 1, 0.0), cal);
  CHECK_FALSE(live.bound());  // without a mapping the joint is a difference (the plan has nothing there)
  CHECK_FALSE(live.begin_take("t", 0.0).ok());
  REQUIRE(live.set_morph_mapping(&mapping));
  live.step(frame(0.02, 2, 0.0), cal);
  REQUIRE(live.bound());
  REQUIRE(live.binding().free_joints == std::vector<uint32_t>{70});
  CHECK_FALSE(live.begin_take("virtual", 0.02, true).ok());  // a virtual device has nothing to move
  REQUIRE(live.begin_take("face", 0.02).ok());
  const double quarter = std::acos(-1.0) / 4;  // 45 degrees: full weight
  for (uint16_t seq = 3; seq <= 8; ++seq) live.step(frame(0.02 * (seq - 1), seq, (seq - 5) * quarter / 2), cal);
  REQUIRE(live.end_take(0.2));
  CHECK(live.last_error().empty());
  const Take& take = rec.takes().at(0);
  const std::vector<int> keyed = channel_keys(take, kWeightsChannel);
  REQUIRE(keyed.size() == 6);
  CHECK(take.keys[keyed.front()].weights[1] == Approx(1.0));  // bend a -45: channel 1 (frown)
  CHECK(take.keys[keyed.back()].weights[0] == Approx(1.0));   // bend a +67: channel 0, clamped
  CHECK(take.keys[keyed.back()].weights[1] == Approx(0.0));
}

// Issue 28: the window steps once per display frame; a stall of the window (loading, a reduction) must not
// become a gap in the take: the frame after it lists the samples in between (PartSample::earlier, the hw
// snapshot keeps 640 ms of them), and the session keys each at its own time.
TEST_CASE("live session: a stalled consumer still keys every sample, at its own time", "[live_session]") {
  SessionFixture f;
  Recorder rec = Recorder::for_skeleton(f.ps.rig.skeleton);
  auto s = LiveSession::create(f.ps.rig, f.ps.plan, rec);
  REQUIRE(s.ok());
  LiveSession& live = **s;
  const DeviceCalibration cal;
  const std::vector<int>& bones = live.live().retarget().bones;
  auto frame_at = [&](uint16_t newest, int earlier) {  // samples newest-earlier .. newest, 20 ms apart
    DeviceFrame fr = f.frame(0.02 * newest, newest);
    for (PartSample& p : fr.samples)
      for (int e = earlier; e >= 1; --e) {
        const uint16_t k = static_cast<uint16_t>(newest - e);
        p.earlier.push_back({0.02 * k, {0.1 * k, 0, 0, 0}, false});
      }
    return fr;
  };
  live.step(frame_at(0, 0), cal);
  live.step(frame_at(1, 1), cal);
  REQUIRE(live.begin_take("t", 0.02).ok());
  live.step(frame_at(2, 2), cal);
  // A stall of 300 ms: the next frame holds 15 samples (the newest and 14 earlier ones; older ones too).
  live.step(frame_at(17, 20), cal);
  live.step(frame_at(18, 20), cal);  // the same samples again: nothing is keyed twice
  REQUIRE(live.end_take(0.02 * 18).ok());
  const Take& take = live.recorder().takes().back();
  CHECK(take.gaps.empty());
  for (int k = 0; k < 3; ++k) {
    const std::vector<int> keys = channel_keys(take, bones[k]);
    INFO("part " << k);
    CHECK(keys.size() == 17);  // samples 2..18
    CHECK(keys.size() == live.part_keys()[k]);
    for (size_t i = 1; i < keys.size(); ++i)
      CHECK(take.keys[keys[i]].time - take.keys[keys[i - 1]].time == Approx(0.02).margin(1e-6));
  }
}
