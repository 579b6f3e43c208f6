// FrameDecoder counters and the TopologyTracker, on hand-made byte streams.
#include <vector>

#include "hw/frame_decoder.h"
#include "hw/host_link.h"
#include "hw/topology.h"
#include "test_support.h"

using namespace tangible::hw;

namespace {
std::vector<uint8_t> frame(uint8_t kind, uint32_t id, uint16_t seq, uint32_t parent = 0,
                           uint8_t port = TG_PORT_EMPTY) {
  uint8_t m[TG_MSG_MAX];
  size_t n = 0;
  if (kind == TG_KIND_DATA) {
    const uint16_t raw[4] = {100, 200, 300, 400};
    n = tg_build_data(m, id, seq, raw);
  } else {
    tg_type_info info{TG_PART_JOINT, TG_SUBTYPE_NONE, {1, 2, 3}, 1, 0, 1};
    n = tg_build_type(m, id, seq, &info);
  }
  if (parent) tg_fill_link(m, n, parent, port);
  std::vector<uint8_t> enc(TG_FRAME_MAX);
  enc.resize(tg_cobs_encode(m, n, enc.data()));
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
  bad[12] ^= 0x40;
  d.feed(bad.data(), bad.size(), 0.2, out);
  CHECK(out.size() == 1);
  CHECK(d.totals().crc_errors == 1);
  CHECK(d.parts().at(9).crc_errors == 1);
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
  enc.resize(tg_cobs_encode(m, n, enc.data()));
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
