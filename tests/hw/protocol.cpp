// The wire protocol of firmware/protocol, as the host uses it: CRCs, COBS, message layout and checks.
#include <cstring>
#include <random>
#include <vector>

#include "firmware/part/tg_queue.h"
#include "firmware/protocol/tg_protocol.h"
#include "test_support.h"

namespace {
std::vector<uint8_t> data_msg(uint32_t id, uint16_t seq) {
  std::vector<uint8_t> m(TG_MSG_MAX);
  const uint16_t raw[4] = {1, 200, 16383, 8192};
  m.resize(tg_build_data(m.data(), id, seq, raw));
  return m;
}
}  // namespace

TEST_CASE("protocol: invalid frames are rejected with a reason", "[hw][protocol]") {
  auto m = data_msg(42, 7);
  CHECK(tg_check(m.data(), 0) == TG_ERR_EMPTY);
  CHECK(tg_check(m.data(), m.size() - 1) == TG_ERR_LENGTH);
  auto v = m;
  v[0] = static_cast<uint8_t>((2u << 4) | TG_KIND_DATA);
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_VERSION);
  v = m;
  v[0] = static_cast<uint8_t>((TG_PROTOCOL_VERSION << 4) | 9u);
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_KIND);
  v = m;
  v[9] ^= 1;  // payload
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_CRC);
  v = m;
  v[m.size() - 5] ^= 1;  // parent id
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_LINK_CRC);
  auto z = data_msg(0, 1);  // creator 0 is never valid
  CHECK(tg_check(z.data(), z.size()) != TG_OK);
  uint8_t out[8];
  const uint8_t bad_cobs[3] = {5, 1, 2};  // code runs past the end
  CHECK(tg_cobs_decode(bad_cobs, 3, out, sizeof out) < 0);
}

TEST_CASE("protocol: CRC check values and COBS round trips", "[hw][protocol]") {
  CHECK(tg_crc32c(reinterpret_cast<const uint8_t*>("123456789"), 9) == 0xE3069283u);
  CHECK(tg_crc16(reinterpret_cast<const uint8_t*>("123456789"), 9) == 0x29B1u);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> in(rng() % 600);
    for (auto& b : in) b = rng() % 3 == 0 ? 0 : static_cast<uint8_t>(rng());
    std::vector<uint8_t> enc(TG_COBS_MAX_ENCODED(in.size()) + 1), dec(in.size() + 1);
    const size_t e = tg_cobs_encode(in.data(), in.size(), enc.data());
    REQUIRE(e <= enc.size());
    REQUIRE(enc[e - 1] == 0);
    for (size_t i = 0; i + 1 < e; ++i) REQUIRE(enc[i] != 0);
    const int d = tg_cobs_decode(enc.data(), e - 1, dec.data(), dec.size());
    REQUIRE(d == static_cast<int>(in.size()));
    REQUIRE((in.empty() || std::memcmp(in.data(), dec.data(), in.size()) == 0));
  }
}

TEST_CASE("protocol: message layout, link fill and the end-to-end CRC", "[hw][protocol]") {
  auto m = data_msg(0xA1B2C3D4u, 300);
  REQUIRE(m.size() == 26);
  CHECK(tg_check(m.data(), m.size()) == TG_OK);
  CHECK(tg_creator_of(m.data()) == 0xA1B2C3D4u);
  CHECK(tg_seq_of(m.data()) == 300);
  CHECK(tg_parent_of(m.data(), m.size()) == 0);
  CHECK(tg_port_of(m.data(), m.size()) == TG_PORT_EMPTY);
  const std::vector<uint8_t> body(m.begin(), m.end() - 7);
  tg_fill_link(m.data(), m.size(), 0x55u, 3);
  CHECK(tg_check(m.data(), m.size()) == TG_OK);
  CHECK(tg_parent_of(m.data(), m.size()) == 0x55u);
  CHECK(tg_port_of(m.data(), m.size()) == 3);
  CHECK(std::equal(body.begin(), body.end(), m.begin()));  // the relay left the body and its CRC alone
  std::vector<uint8_t> f(TG_MSG_MAX);
  tg_type_info info{TG_PART_SPLITTER, 2, {1, 2, 3}, 1, 0, 3};
  f.resize(tg_build_type(f.data(), 9, 1, &info));
  CHECK(tg_check(f.data(), f.size()) == TG_OK);
  const int16_t q[4] = {TG_Q14_ONE, 0, -5, 7};
  f.resize(TG_MSG_MAX);
  f.resize(tg_build_child(f.data(), 9, 2, 4, q));
  CHECK(f.size() == 27);
  CHECK(tg_check(f.data(), f.size()) == TG_OK);
  uint8_t p[TG_POLL_SIZE], e[TG_END_SIZE];
  CHECK(tg_check(p, tg_build_poll(p, 12)) == TG_OK);
  CHECK(tg_check(e, tg_build_end(e, 9, 0)) == TG_OK);
}

TEST_CASE("protocol: every single-byte corruption of a frame is rejected", "[hw][protocol]") {
  auto m = data_msg(77, 5);
  tg_fill_link(m.data(), m.size(), 1234, 1);
  for (size_t i = 0; i < m.size(); ++i)
    for (int x = 1; x < 256; ++x) {
      auto v = m;
      v[i] ^= static_cast<uint8_t>(x);
      REQUIRE(tg_check(v.data(), v.size()) != TG_OK);
    }
}

TEST_CASE("protocol: the framer resynchronises after a lost byte", "[hw][protocol]") {
  std::vector<uint8_t> wire;
  for (uint16_t s = 0; s < 3; ++s) {
    auto m = data_msg(5, s);
    std::vector<uint8_t> enc(TG_FRAME_MAX);
    enc.resize(tg_cobs_encode(m.data(), m.size(), enc.data()));
    wire.insert(wire.end(), enc.begin(), enc.end());
  }
  wire.erase(wire.begin() + 10);  // inside the first frame
  tg_framer f;
  tg_framer_reset(&f);
  std::vector<uint16_t> seqs;
  uint8_t m[TG_MSG_MAX];
  for (uint8_t b : wire) {
    const int n = tg_framer_push(&f, b, m);
    if (n > 0 && tg_check(m, static_cast<size_t>(n)) == TG_OK) seqs.push_back(tg_seq_of(m));
  }
  CHECK(seqs == std::vector<uint16_t>{1, 2});
  // An over-long run without delimiter is discarded as one oversize frame.
  tg_framer_reset(&f);
  int oversize = 0;
  for (int i = 0; i < 100; ++i) oversize += tg_framer_push(&f, 0x11, m) == TG_ERR_OVERSIZE;
  oversize += tg_framer_push(&f, 0, m) == TG_ERR_OVERSIZE;
  CHECK(oversize == 1);
}

TEST_CASE("queue: keeps the newest DATA per creator, in order, bounded", "[hw][protocol]") {
  tg_queue q;
  tg_queue_init(&q);
  uint8_t out[TG_MSG_MAX];
  CHECK(tg_queue_pop(&q, out) == 0);
  auto a0 = data_msg(1, 0), b0 = data_msg(2, 0), a1 = data_msg(1, 1);
  std::vector<uint8_t> t(TG_MSG_MAX);
  tg_type_info info{TG_PART_JOINT, TG_SUBTYPE_NONE, {0, 0, 0}, 1, 0, 1};
  t.resize(tg_build_type(t.data(), 1, 2, &info));
  tg_queue_push(&q, a0.data(), a0.size());
  tg_queue_push(&q, b0.data(), b0.size());
  tg_queue_push(&q, t.data(), t.size());
  tg_queue_push(&q, a1.data(), a1.size());
  CHECK(tg_queue_count(&q) == 3);
  CHECK(q.superseded == 1);
  // Order: b0, type(1, seq 2)... and a1 at the tail, so creator 1's sequence stays increasing.
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_creator_of(out) == 2 && tg_seq_of(out) == 0));
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_kind_of(out) == TG_KIND_TYPE && tg_seq_of(out) == 2));
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_creator_of(out) == 1 && tg_seq_of(out) == 1));
  for (uint32_t id = 1; id <= TG_QUEUE_SLOTS + 5; ++id) {
    auto m = data_msg(id, 0);
    tg_queue_push(&q, m.data(), m.size());
  }
  CHECK(tg_queue_count(&q) == TG_QUEUE_SLOTS);
  CHECK(q.dropped == 5);
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK(tg_creator_of(out) == 6);  // the oldest ones went
}
