// FrameDecoder counters and the TopologyTracker, on hand-made byte streams.
#include <random>
#include <vector>

#include "hw/fec_repair.h"
#include "hw/frame_decoder.h"
#include "hw/host_link.h"
#include "hw/topology.h"
#include "test_support.h"
#include "tests/hw/v1_frames.h"
#include "tests/hw/v2_frames.h"

using namespace tangible::hw;

namespace {
// A version-3 frame on the wire (COBS, parity, delimiter). DATA: sample number = seq, the previous
// sample 20 ms old (none for sample 0), angles that tell the samples apart.
std::vector<uint8_t> frame(uint8_t kind, uint32_t id, uint16_t seq, uint32_t parent = 0,
                           uint8_t port = TG_PORT_EMPTY) {
  uint8_t m[TG_MSG_MAX];
  size_t n = 0;
  if (kind == TG_KIND_DATA) {
    tg_data_info d{};
    d.sample = seq;
    for (int i = 0; i < 4; ++i) {
      d.raw[i] = static_cast<uint16_t>(100 * (i + 1) + seq);
      d.prev_raw[i] = static_cast<uint16_t>(100 * (i + 1) + seq - 1);
    }
    d.prev_age_ms = seq > 0 ? 20 : 0;
    n = tg_build_data(m, id, seq, &d);
  } else {
    tg_type_info info{TG_PART_JOINT, TG_SUBTYPE_NONE, {1, 2, 3}, 1, 0, 1};
    n = tg_build_type(m, id, seq, &info);
  }
  if (parent) tg_fill_link(m, n, parent, port);
  std::vector<uint8_t> enc(TG_FRAME_MAX);
  enc.resize(tg_wire_frame(m, n, enc.data()));
  return enc;
}
}  // namespace

TEST_CASE("decoder: garbage and corrupted frames are counted, never accepted", "[hw][decoder]") {
  FrameDecoder d;
  std::vector<Message> out;
  const uint8_t junk[] = {0, 0, 1, 2, 3, 0, 0xFF, 0xFF, 0};
  d.feed(junk, sizeof junk, 0.0, out);
  CHECK(out.empty());
  CHECK(d.totals().rejected() == 2);
  auto f = frame(TG_KIND_DATA, 9, 0);
  d.feed(f.data(), f.size(), 0.1, out);  // known part now
  REQUIRE(out.size() == 1);
  auto bad = frame(TG_KIND_DATA, 9, 1);
  for (size_t i : {3u, 12u, 20u, 30u}) bad[i] ^= 0x40;  // 4 symbols: beyond the parity's reach
  d.feed(bad.data(), bad.size(), 0.2, out);
  CHECK(out.size() == 1);
  CHECK(d.totals().rejected() == 3);  // (a byte of the COBS structure may be among them: counted as COBS)
  CHECK(d.totals().repaired == 0);
  auto crc = frame(TG_KIND_DATA, 9, 1);
  crc.pop_back();
  crc.resize(crc.size() - TG_FEC_WIRE);  // no parity (as a version-1 frame): a CRC error, not repairable
  crc[12] ^= 0x40;
  crc.push_back(0);
  d.feed(crc.data(), crc.size(), 0.25, out);
  CHECK(d.totals().crc_errors == 1);
  CHECK(d.parts().at(9).crc_errors == 1);
  auto one = frame(TG_KIND_DATA, 9, 2);
  one[12] ^= 0x40;  // one substituted byte: repaired by the parity
  d.feed(one.data(), one.size(), 0.3, out);
  REQUIRE(out.size() >= 2);
  CHECK(out.back().seq == 2);
  CHECK(d.totals().repaired == 1);
}

TEST_CASE("decoder: sequence gaps count losses, reboots and long silences resynchronise", "[hw][decoder]") {
  FrameDecoder d;
  std::vector<Message> out;
  for (uint16_t s : {0, 1, 2, 5, 6}) {
    auto f = frame(TG_KIND_DATA, 3, s);
    d.feed(f.data(), f.size(), 0.01 * s, out);
  }
  CHECK(d.parts().at(3).lost == 2);
  auto r = frame(TG_KIND_DATA, 3, 0);  // rebooted
  d.feed(r.data(), r.size(), 0.1, out);
  CHECK(d.parts().at(3).restarts == 1);
  CHECK(d.parts().at(3).lost == 2);
  auto later = frame(TG_KIND_DATA, 3, 500);  // back after 5 s away: not counted as 499 lost
  d.feed(later.data(), later.size(), 5.1, out);
  CHECK(d.parts().at(3).lost == 2);
  CHECK(d.parts().at(3).received == 7);
  CHECK(d.parts().at(3).last_seen == 5.1);
  // Split across feeds byte by byte: same result as in one piece.
  auto f = frame(TG_KIND_TYPE, 4, 0);
  for (uint8_t b : f) d.feed(&b, 1, 6.0, out);
  CHECK(d.parts().at(4).type == 1);
}

TEST_CASE("decoder: the parity repairs substituted and lost bytes, and nothing else", "[hw][decoder][fec]") {
  uint8_t msg[TG_MSG_MAX];
  // Invalid first: a frame of no message length, an empty one, a clean frame damaged beyond repair.
  const uint8_t odd[5] = {1, 2, 3, 4, 5};
  CHECK(fec_repair(odd, sizeof odd, msg).length == 0);
  CHECK(fec_repair(odd, 0, msg).length == 0);
  std::mt19937 rng(11);
  int beyond_accepted = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const uint8_t kind = trial % 3 == 0 ? TG_KIND_TYPE : TG_KIND_DATA;
    auto w = frame(kind, 0x1000u + trial, static_cast<uint16_t>(trial), trial % 2 ? 0x55u : 0u, 1);
    w.pop_back();  // the delimiter
    uint8_t clean[TG_MSG_MAX];
    const int n = tg_cobs_decode(w.data(), w.size() - TG_FEC_WIRE, clean, TG_MSG_MAX);
    REQUIRE(n > 0);
    // Substituted bytes among the COBS bytes; a packed parity byte changed touches two symbols (below).
    auto sub = [&](std::vector<uint8_t>& v) {
      const size_t at = rng() % (v.size() - TG_FEC_WIRE);
      uint8_t x = 0;
      while (x == 0 || x == v[at]) x = static_cast<uint8_t>(rng());
      v[at] = x;  // a substituted byte (never the delimiter)
    };
    auto drop = [&](std::vector<uint8_t>& v) { v.erase(v.begin() + static_cast<long>(rng() % v.size())); };
    const size_t middle = w.size() - TG_FEC_WIRE + 1 + rng() % 3;  // packed parity bytes 1..3
    const int scenario = trial % 8;
    auto v = w;
    switch (scenario) {
      case 0: sub(v); break;
      case 1: sub(v); sub(v); break;
      case 2: drop(v); break;
      case 3: drop(v); sub(v); break;
      case 4: drop(v); drop(v); break;
      case 5: sub(v); sub(v); sub(v); sub(v); sub(v); break;  // beyond the code
      case 6: v[middle] ^= 0x21; break;                        // two parity symbols
      case 7: v.erase(v.begin() + static_cast<long>(middle)); sub(v); break;  // two erased, one substituted
    }
    const FecRepairResult r = fec_repair(v.data(), v.size(), msg);
    if (scenario == 5) {
      beyond_accepted += r.length > 0;
      if (r.length > 0) CHECK(std::memcmp(msg, clean, static_cast<size_t>(n)) == 0);  // never a wrong message
      continue;
    }
    INFO("trial " << trial << " scenario " << scenario);
    REQUIRE(r.length == n);
    CHECK(std::memcmp(msg, clean, static_cast<size_t>(n)) == 0);
    CHECK(r.lost_bytes == (scenario == 2 || scenario == 3 || scenario == 7 ? 1 : scenario == 4 ? 2 : 0));
  }
  CHECK(beyond_accepted < 5);  // five substitutions: the CRCs reject what the parity cannot fix
}

TEST_CASE("decoder: two frames run together by a lost delimiter are split again", "[hw][decoder][fec]") {
  // Invalid first: garbage of two frames' length is not split into anything.
  {
    FrameDecoder d;
    std::vector<Message> out;
    std::vector<uint8_t> junk(90, 0x5a);
    junk.push_back(0);
    d.feed(junk.data(), junk.size(), 0.0, out);
    CHECK(out.empty());
    CHECK(d.totals().split == 0);
    CHECK(d.totals().rejected() == 1);
  }
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const uint8_t first_kind = trial % 3 == 0 ? TG_KIND_TYPE : TG_KIND_DATA;
    auto a = frame(first_kind, 0x300u, static_cast<uint16_t>(2 * trial + 1));
    auto b = frame(TG_KIND_DATA, 0x301u, static_cast<uint16_t>(2 * trial + 2), 0x300u, 0);
    const int scenario = trial % 4;
    if (scenario == 1 || scenario == 3) a.back() = static_cast<uint8_t>(1 + rng() % 255);  // delimiter changed
    else a.pop_back();                                                                  // delimiter lost
    if (scenario >= 2) {  // and a byte substituted in the first frame
      const size_t at = rng() % a.size();
      uint8_t x = 0;
      while (x == 0 || x == a[at]) x = static_cast<uint8_t>(rng());
      if (at + 1 < a.size() || scenario == 2) a[at] = x;
    }
    FrameDecoder d;
    std::vector<Message> out;
    std::vector<uint8_t> wire = a;
    wire.insert(wire.end(), b.begin(), b.end());
    d.feed(wire.data(), wire.size(), 1.0, out);
    INFO("trial " << trial << " scenario " << scenario);
    REQUIRE(out.size() == 2);
    CHECK(out[0].creator == 0x300u);
    CHECK(static_cast<uint8_t>(out[0].kind) == first_kind);
    CHECK(out[1].creator == 0x301u);
    CHECK(out[1].parent == 0x300u);
    CHECK(d.totals().split == 1);
    CHECK(d.totals().rejected() == 0);
  }
}

TEST_CASE("decoder: a lost sample is recovered from the next DATA message at its own time", "[hw][decoder]") {
  FrameDecoder d;
  std::vector<Message> out;
  // Samples 0..11 of part 7, every 20 ms; the frames of samples 4, 7 and 8 never arrive.
  for (uint16_t s = 0; s < 12; ++s) {
    if (s == 4 || s == 7 || s == 8) continue;
    auto f = frame(TG_KIND_DATA, 7, s);
    d.feed(f.data(), f.size(), 1.0 + 0.02 * s + 0.003, out);
  }
  std::vector<Message> recovered;
  for (const Message& m : out)
    if (m.recovered) recovered.push_back(m);
  REQUIRE(recovered.size() == 2);
  CHECK(recovered[0].sample == 4);
  CHECK(recovered[0].time == Approx(1.0 + 0.02 * 4 + 0.003).margin(1e-9));  // the carrier's minus 20 ms
  CHECK(recovered[0].raw_angles[0] == 104);
  CHECK(recovered[1].sample == 8);  // 7 is gone for good: only the previous sample travels again
  const PartCounters& c = d.parts().at(7);
  CHECK(c.samples == 9);
  CHECK(c.samples_recovered == 2);
  CHECK(c.samples_lost == 1);
  CHECK(c.samples_sent() == 12);
  CHECK(c.lost == 3);  // messages: what the link lost, whatever was recovered
  CHECK(c.longest_data_gap == Approx(0.04).margin(1e-9));  // 6 -> 8 (recovered): 7 is missing
  CHECK(c.data_gaps == 0);
  CHECK(c.version == TG_PROTOCOL_VERSION);
  // The recovered message comes just before its carrier.
  for (size_t i = 0; i + 1 < out.size(); ++i)
    if (out[i].recovered) CHECK(out[i + 1].sample == out[i].sample + 1);
  // A silence of 0.3 s: a device gap.
  auto late = frame(TG_KIND_DATA, 7, 30);
  d.feed(late.data(), late.size(), 1.0 + 0.02 * 11 + 0.3, out);
  CHECK(d.parts().at(7).data_gaps == 1);
  CHECK(d.parts().at(7).samples_lost == 1 + 17);
}

TEST_CASE("decoder: version-1 frames decode, and the part is said to speak version 1", "[hw][decoder]") {
  FrameDecoder d;
  std::vector<Message> out;
  const uint16_t raw[4] = {5, 6, 7, 8};
  for (uint16_t s = 0; s < 3; ++s) {
    const auto w = tangible::test::v1_wire(tangible::test::v1_data_message(0x42u, s, raw, 0x10u, 2));
    d.feed(w.data(), w.size(), 0.02 * s, out);
  }
  REQUIRE(out.size() == 3);
  CHECK(out[0].version == TG_PROTOCOL_VERSION_V1);
  CHECK(out[2].raw_angles == std::array<uint16_t, 4>{5, 6, 7, 8});
  CHECK(out[2].parent == 0x10u);
  CHECK(out[2].port == 2);
  CHECK_FALSE(out[2].recovered);
  CHECK(d.parts().at(0x42u).version == TG_PROTOCOL_VERSION_V1);
  CHECK(d.parts().at(0x42u).samples == 3);
  CHECK(d.totals().version1 == 3);
  // A damaged version-1 frame has no parity: rejected.
  auto w = tangible::test::v1_wire(tangible::test::v1_data_message(0x42u, 3, raw));
  w[6] ^= 0x01;
  d.feed(w.data(), w.size(), 0.1, out);
  CHECK(out.size() == 3);
  CHECK(d.totals().crc_errors == 1);
}

TEST_CASE("decoder: version-2 frames decode, repair and recover, and the part is said to speak version 2",
          "[hw][decoder]") {
  FrameDecoder d;
  std::vector<Message> out;
  auto wire = [](uint16_t s) {
    const uint16_t raw[4] = {static_cast<uint16_t>(5000 + 700 * s), 6, 7, 8};
    const uint16_t prev[4] = {static_cast<uint16_t>(5000 + 700 * (s - 1)), 6, 7, 8};  // 700 steps apart
    return tangible::test::v2_wire(tangible::test::v2_data_message(0x43u, s, s, raw, s ? 20 : 0, prev, 0x10u, 1));
  };
  for (uint16_t s = 0; s < 3; ++s) {
    const auto w = wire(s);
    d.feed(w.data(), w.size(), 0.02 * s, out);
  }
  REQUIRE(out.size() == 3);
  CHECK(out[0].version == TG_PROTOCOL_VERSION_V2);
  CHECK(out[2].sample == 2);
  CHECK(out[2].prev_raw[0] == 5700);
  CHECK(d.parts().at(0x43u).version == TG_PROTOCOL_VERSION_V2);
  // A substituted byte and a lost byte: repaired with the nibble parity.
  auto sub = wire(3);
  sub[10] ^= 0x21;
  auto lost = wire(4);
  lost.erase(lost.begin() + 20);
  d.feed(sub.data(), sub.size(), 0.06, out);
  d.feed(lost.data(), lost.size(), 0.08, out);
  CHECK(d.totals().repaired == 2);
  REQUIRE(out.size() == 5);
  // Sample 5 lost, recovered from 6 at its own time with its full angles.
  const auto six = wire(6);
  d.feed(six.data(), six.size(), 0.12, out);
  REQUIRE(out.size() == 7);
  CHECK(out[5].recovered);
  CHECK(out[5].sample == 5);
  CHECK(out[5].raw_angles[0] == 5000 + 700 * 5);
  CHECK(out[5].time == Approx(0.10).margin(1e-9));
  CHECK(d.parts().at(0x43u).samples_recovered == 1);
  CHECK(d.parts().at(0x43u).samples_lost == 0);
}

TEST_CASE("host link: two samples of a part in one read keep their own times", "[hw][decoder]") {
  HostLink link;
  // Invalid first: a version-1 part says no age, so its two samples keep the read's time.
  const uint16_t raw[4] = {1, 2, 3, 4};
  std::vector<uint8_t> both = tangible::test::v1_wire(tangible::test::v1_data_message(0x61u, 0, raw));
  const auto v1b = tangible::test::v1_wire(tangible::test::v1_data_message(0x61u, 1, raw));
  both.insert(both.end(), v1b.begin(), v1b.end());
  link.feed(both.data(), both.size(), 1.0);
  const PartState* p1 = nullptr;
  const DeviceState s1 = link.snapshot(1.0);
  for (const PartState& p : s1.parts)
    if (p.id == 0x61u) p1 = &p;
  REQUIRE(p1 != nullptr);
  REQUIRE(p1->recent_samples.size() == 2);
  CHECK(p1->recent_samples[0].time == 1.0);
  // Version 3: samples 1 and 2 in one read (1 after 0 alone): sample 1 at 2's arrival minus its 20 ms.
  auto f0 = frame(TG_KIND_DATA, 0x62u, 0), f1 = frame(TG_KIND_DATA, 0x62u, 1), f2 = frame(TG_KIND_DATA, 0x62u, 2);
  link.feed(f0.data(), f0.size(), 2.0);
  f1.insert(f1.end(), f2.begin(), f2.end());
  link.feed(f1.data(), f1.size(), 2.05);
  const DeviceState s2 = link.snapshot(2.05);
  const PartState* p2 = nullptr;
  for (const PartState& p : s2.parts)
    if (p.id == 0x62u) p2 = &p;
  REQUIRE(p2 != nullptr);
  REQUIRE(p2->recent_samples.size() == 3);
  CHECK(p2->recent_samples[0].time == 2.0);
  CHECK(p2->recent_samples[1].time == Approx(2.03).margin(1e-9));
  CHECK(p2->recent_samples[2].time == 2.05);
}

TEST_CASE("topology: tree from parent ids, 2 s detach with subtree, re-plug, type change", "[hw][topology]") {
  HostLink link;
  auto feed = [&](const std::vector<uint8_t>& f, double t) { link.feed(f.data(), f.size(), t); };
  // root 1 at the host, splitter 2 (heard only as a relay first) under 1, joint 3 at outlet 4 of 2.
  feed(frame(TG_KIND_DATA, 1, 0), 0.0);
  feed(frame(TG_KIND_DATA, 3, 0, 2, 4), 0.01);
  feed(frame(TG_KIND_TYPE, 2, 0, 1, 0), 0.01);
  auto ev = link.take_events();
  CHECK(ev.size() == 3);
  const auto& parts = link.topology().parts();
  CHECK(parts.at(3).parent == 2);
  CHECK(parts.at(3).port == 4);
  CHECK(parts.at(2).parent == 1);
  CHECK(parts.at(1).parent == 0);
  auto tree = link.topology().attached_tree();
  REQUIRE(tree.size() == 3);
  CHECK(tree[0]->id == 1);
  CHECK(tree[1]->id == 2);
  CHECK(tree[2]->id == 3);
  // 1 keeps talking; 2 and 3 go silent after t = 0.01: detached at 2.01 s, the subtree with its root.
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.01 * k;
    feed(frame(TG_KIND_DATA, 1, static_cast<uint16_t>(k)), t);
    link.tick(t);
  }
  ev = link.take_events();
  REQUIRE(ev.size() == 2);
  CHECK(ev[0].kind == TopologyEventKind::kDetached);
  CHECK(ev[0].id == 2);
  CHECK(ev[0].time == Approx(2.01).margin(0.011));
  CHECK(ev[1].id == 3);
  CHECK(!parts.at(3).attached);
  CHECK(parts.at(1).attached);
  // Re-plugged (sequence from 0 again): recognised, same id, attach event flagged as a re-plug.
  feed(frame(TG_KIND_DATA, 3, 0, 2, 4), 3.1);
  ev = link.take_events();
  REQUIRE(ev.size() == 2);
  CHECK(ev[0].id == 2);
  CHECK(ev[1].kind == TopologyEventKind::kAttached);
  CHECK(ev[1].replug);
  // A TYPE message with other contents: type changed.
  uint8_t m[TG_MSG_MAX];
  tg_type_info other{TG_PART_SPLITTER, 1, {9, 9, 9}, 1, 0, 2};
  const size_t n = tg_build_type(m, 2, 7, &other);
  tg_fill_link(m, n, 1, 0);
  std::vector<uint8_t> enc(TG_FRAME_MAX);
  enc.resize(tg_wire_frame(m, n, enc.data()));
  feed(enc, 3.2);
  ev = link.take_events();
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == TopologyEventKind::kTypeChanged);
  const DeviceState s = link.snapshot(3.2);
  REQUIRE(s.find(3) != nullptr);
  CHECK(s.find(3)->has_angles);
  CHECK(s.find(3)->attach_count == 2);
  CHECK(s.find(2)->type.subtype == 1);
  // Plugged into another outlet of the same splitter while attached: moved.
  feed(frame(TG_KIND_DATA, 3, 1, 2, 1), 3.3);
  ev = link.take_events();
  REQUIRE(ev.size() == 1);
  CHECK(ev[0].kind == TopologyEventKind::kMoved);
  CHECK(ev[0].port == 1);
  CHECK(link.topology().parts().at(3).port == 1);
}
