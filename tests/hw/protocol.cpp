// The wire protocol of firmware/protocol, as the host uses it: CRCs, COBS, message layout and checks.
#include <cstring>
#include <random>
#include <vector>

#include "firmware/part/tg_queue.h"
#include "firmware/protocol/tg_protocol.h"
#include "test_support.h"
#include "tests/hw/v1_frames.h"
#include "tests/hw/v2_frames.h"

namespace {
std::vector<uint8_t> data_msg(uint32_t id, uint16_t seq) {
  std::vector<uint8_t> m(TG_MSG_MAX);
  tg_data_info d{};
  d.sample = static_cast<uint16_t>(seq / 2);
  d.raw[0] = 1;
  d.raw[1] = 200;
  d.raw[2] = 16383;
  d.raw[3] = 8192;
  d.prev_age_ms = 20;
  d.prev_raw[0] = 1;
  d.prev_raw[1] = 190;
  d.prev_raw[2] = 16383;
  d.prev_raw[3] = 8192;
  m.resize(tg_build_data(m.data(), id, seq, &d));
  return m;
}
}  // namespace

TEST_CASE("protocol: invalid frames are rejected with a reason", "[hw][protocol]") {
  auto m = data_msg(42, 7);
  CHECK(tg_check(m.data(), 0) == TG_ERR_EMPTY);
  CHECK(tg_check(m.data(), m.size() - 1) == TG_ERR_LENGTH);
  auto v = m;
  v[0] = static_cast<uint8_t>((4u << 4) | TG_KIND_DATA);
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_VERSION);
  v[0] = static_cast<uint8_t>((TG_PROTOCOL_VERSION_V1 << 4) | TG_KIND_DATA);  // a v3 length under a v1 header
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_LENGTH);
  v[0] = static_cast<uint8_t>((TG_PROTOCOL_VERSION_V2 << 4) | TG_KIND_DATA);  // ... under a v2 header
  CHECK(tg_check(v.data(), v.size()) == TG_ERR_LENGTH);
  uint8_t poll[TG_POLL_SIZE];
  for (uint8_t version : {2u, 3u}) {
    tg_build_poll(poll, 3);
    poll[0] = static_cast<uint8_t>((version << 4) | TG_KIND_POLL);  // POLL and END stay version 1
    CHECK(tg_check(poll, sizeof poll) == TG_ERR_VERSION);
  }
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
  REQUIRE(m.size() == 33);
  CHECK(tg_version_of(m.data()) == TG_PROTOCOL_VERSION);
  tg_data_info d{};
  tg_data_of(m.data(), &d);
  CHECK(d.sample == 150);
  CHECK(d.raw[2] == 16383);
  CHECK(d.prev_age_ms == 20);
  CHECK(d.prev_raw[1] == 190);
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
    enc.resize(tg_wire_frame(m.data(), m.size(), enc.data()));
    REQUIRE(enc.size() == 34 + TG_FEC_WIRE + 1);
    wire.insert(wire.end(), enc.begin(), enc.end());
  }
  wire.erase(wire.begin() + 10);  // inside the first frame (a relay does not repair: it drops the frame)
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

TEST_CASE("queue: keeps the newest two DATA per creator, in order, bounded", "[hw][protocol]") {
  tg_queue q;
  tg_queue_init(&q);
  uint8_t out[TG_MSG_MAX];
  CHECK(tg_queue_pop(&q, out) == 0);
  auto a0 = data_msg(1, 0), b0 = data_msg(2, 0), a1 = data_msg(1, 1), a3 = data_msg(1, 3);
  std::vector<uint8_t> t(TG_MSG_MAX);
  tg_type_info info{TG_PART_JOINT, TG_SUBTYPE_NONE, {0, 0, 0}, 1, 0, 1};
  t.resize(tg_build_type(t.data(), 1, 2, &info));
  tg_queue_push(&q, a0.data(), a0.size());
  tg_queue_push(&q, b0.data(), b0.size());
  tg_queue_push(&q, t.data(), t.size());
  tg_queue_push(&q, a1.data(), a1.size());
  CHECK(tg_queue_count(&q) == 4);  // two DATA of creator 1: both kept (the second carries the first again)
  CHECK(q.superseded == 0);
  tg_queue_push(&q, a3.data(), a3.size());
  CHECK(tg_queue_count(&q) == 4);  // a third: the oldest of them goes
  CHECK(q.superseded == 1);
  // Order: b0, type(1, seq 2), a1, a3 at the tail, so creator 1's sequence stays increasing.
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_creator_of(out) == 2 && tg_seq_of(out) == 0));
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_kind_of(out) == TG_KIND_TYPE && tg_seq_of(out) == 2));
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_creator_of(out) == 1 && tg_seq_of(out) == 1));
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK((tg_creator_of(out) == 1 && tg_seq_of(out) == 3));
  for (uint32_t id = 1; id <= TG_QUEUE_SLOTS + 5; ++id) {
    auto m = data_msg(id, 0);
    tg_queue_push(&q, m.data(), m.size());
  }
  CHECK(tg_queue_count(&q) == TG_QUEUE_SLOTS);
  CHECK(q.dropped == 5);
  REQUIRE(tg_queue_pop(&q, out) > 0);
  CHECK(tg_creator_of(out) == 6);  // the oldest ones went
}

TEST_CASE("protocol: version-1 frames are still accepted by tg_check and the framer", "[hw][protocol]") {
  const uint16_t raw[4] = {10, 20, 30, 40};
  auto m = tangible::test::v1_data_message(0x77u, 9, raw);
  REQUIRE(m.size() == 26);
  CHECK(tg_frame_size_v(TG_PROTOCOL_VERSION_V1, TG_KIND_DATA) == 26);
  CHECK(tg_check(m.data(), m.size()) == TG_OK);
  CHECK(tg_version_of(m.data()) == TG_PROTOCOL_VERSION_V1);
  m[8] ^= 4;
  CHECK(tg_check(m.data(), m.size()) == TG_ERR_CRC);
  m[8] ^= 4;
  tg_fill_link(m.data(), m.size(), 0x99u, 2);  // a version-2 relay fills a version-1 message alike
  CHECK(tg_check(m.data(), m.size()) == TG_OK);
  CHECK(tg_parent_of(m.data(), m.size()) == 0x99u);
  const auto wire = tangible::test::v1_wire(m);
  tg_framer f;
  tg_framer_reset(&f);
  uint8_t out[TG_MSG_MAX];
  int n = 0;
  for (uint8_t b : wire) n = tg_framer_push(&f, b, out);
  REQUIRE(n == 26);
  CHECK(std::memcmp(out, m.data(), 26) == 0);
}

TEST_CASE("protocol: the parity makes a Reed-Solomon codeword, zero-free and tagged", "[hw][protocol]") {
  // Invalid first: too short to carry parity, or an untagged byte among the last five.
  uint8_t short_frame[TG_FEC_WIRE] = {0x81, 0x82, 0x83, 0x84, 0x85};
  CHECK_FALSE(tg_fec_tagged(short_frame, sizeof short_frame));
  uint8_t short_v2[TG_FEC_WIRE_V2] = {0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6, 0xA7, 0xA8};
  CHECK_FALSE(tg_fec_tagged_v2(short_v2, sizeof short_v2));
  auto m = data_msg(0x1234u, 77);
  std::vector<uint8_t> w(TG_FRAME_MAX);
  w.resize(tg_wire_frame(m.data(), m.size(), w.data()));
  REQUIRE(w.back() == 0);
  for (size_t i = 0; i + 1 < w.size(); ++i) REQUIRE(w[i] != 0);
  // Codeword: the parity of (symbols, parity) is zero (the remainder of a multiple of the generator).
  std::vector<uint8_t> sym(w.begin(), w.begin() + 34);
  uint8_t p[TG_FEC_SYMBOLS], unpacked[TG_FEC_SYMBOLS];
  tg_fec_parity(sym.data(), sym.size(), p);
  tg_fec_unpack(w.data() + 34, unpacked);  // the 5 packed bytes carry the 4 symbols
  CHECK(std::memcmp(p, unpacked, TG_FEC_SYMBOLS) == 0);
  CHECK((w[38] & 0x07) == 0);  // the last byte's 3 spare bits
  CHECK(tg_fec_tagged(w.data(), w.size() - 1));
  CHECK_FALSE(tg_fec_tagged_v2(w.data(), w.size() - 1));
  w[w.size() - 3] = 0x35;
  CHECK_FALSE(tg_fec_tagged(w.data(), w.size() - 1));
  sym.insert(sym.end(), p, p + TG_FEC_SYMBOLS);
  uint8_t zero[TG_FEC_SYMBOLS];
  tg_fec_parity(sym.data(), sym.size(), zero);
  CHECK((zero[0] | zero[1] | zero[2] | zero[3]) == 0);
  sym[5] ^= 0x40;
  tg_fec_parity(sym.data(), sym.size(), zero);
  CHECK((zero[0] | zero[1] | zero[2] | zero[3]) != 0);
  // POLL and END carry no parity.
  uint8_t poll[TG_POLL_SIZE], pw[TG_FRAME_MAX];
  CHECK(tg_wire_frame(poll, tg_build_poll(poll, 4), pw) == TG_COBS_MAX_ENCODED(TG_POLL_SIZE) + 1);
}

TEST_CASE("protocol: version 3 sends the previous sample as scaled differences", "[hw][protocol]") {
  auto build = [](const uint16_t raw[4], const uint16_t prev[4], uint8_t age) {
    tg_data_info d{};
    d.sample = 5;
    for (int i = 0; i < 4; ++i) {
      d.raw[i] = raw[i];
      d.prev_raw[i] = prev[i];
    }
    d.prev_age_ms = age;
    uint8_t m[TG_MSG_MAX];
    const size_t n = tg_build_data(m, 3, 1, &d);
    REQUIRE(n == 33);
    REQUIRE(tg_check(m, n) == TG_OK);
    tg_data_info out{};
    tg_data_of(m, &out);
    return std::make_pair(out, m[TG_HEADER_SIZE + 10] >> 6);
  };
  auto steps_off = [](uint16_t a, uint16_t b) {
    const int d = (a - b + 16384) % 16384;
    return std::min(d, 16384 - d);
  };
  // Invalid first: too old for the byte's 6 bits, or too far apart for 127 * 8 steps: sent without.
  const uint16_t raw[4] = {100, 16380, 8000, 4000};
  const uint16_t far[4] = {100 + 1100, 16380, 8000, 4000};
  CHECK(build(raw, raw, TG_PREV_AGE_MAX + 1).first.prev_age_ms == 0);
  CHECK(build(raw, far, 20).first.prev_age_ms == 0);
  CHECK(build(raw, raw, 0).first.prev_age_ms == 0);
  // Exact within 127 steps, across the wrap of a turn too (16380 -> 5 is 9 steps).
  const uint16_t near[4] = {227, 5, 7873, 4000};
  auto [d, shift] = build(raw, near, 20);
  CHECK(shift == 0);
  CHECK(d.prev_age_ms == 20);
  for (int i = 0; i < 4; ++i) CHECK(d.prev_raw[i] == near[i]);
  // Wider differences take a shift and come back within half its step.
  for (int widest : {128, 300, 700, 1016}) {
    const uint16_t prev[4] = {static_cast<uint16_t>(100 + widest), static_cast<uint16_t>(16380 - widest / 3),
                              8001, static_cast<uint16_t>(4000 - widest / 2)};
    auto [e, s] = build(raw, prev, 21);
    CAPTURE(widest);
    CHECK(s >= 1);
    CHECK(e.prev_age_ms == 21);
    for (int i = 0; i < 4; ++i) CHECK(steps_off(e.prev_raw[i], prev[i]) <= (1 << (s - 1)));
  }
}

TEST_CASE("protocol: version-2 frames are still accepted by tg_check and the framer", "[hw][protocol]") {
  const uint16_t raw[4] = {10, 20, 30, 40}, prev[4] = {9000, 19, 31, 16000};
  auto m = tangible::test::v2_data_message(0x78u, 9, 4, raw, 20, prev);
  REQUIRE(m.size() == 37);
  CHECK(tg_frame_size_v(TG_PROTOCOL_VERSION_V2, TG_KIND_DATA) == 37);
  CHECK(tg_check(m.data(), m.size()) == TG_OK);
  m[9] ^= 4;
  CHECK(tg_check(m.data(), m.size()) == TG_ERR_CRC);
  m[9] ^= 4;
  tg_data_info d{};
  tg_data_of(m.data(), &d);
  CHECK(d.sample == 4);
  CHECK(d.prev_age_ms == 20);
  CHECK(d.prev_raw[0] == 9000);  // in full: no difference limit in version 2
  CHECK(d.prev_raw[3] == 16000);
  tg_fill_link(m.data(), m.size(), 0x99u, 2);  // a version-3 relay fills a version-2 message alike
  CHECK(tg_check(m.data(), m.size()) == TG_OK);
  // The relay sends it on with version-2 parity, exactly as a version-2 part did.
  const auto wire = tangible::test::v2_wire(m);
  uint8_t mine[TG_FRAME_MAX];
  const size_t w = tg_wire_frame(m.data(), m.size(), mine);
  REQUIRE(w == wire.size());
  CHECK(std::memcmp(mine, wire.data(), w) == 0);
  tg_framer f;
  tg_framer_reset(&f);
  uint8_t out[TG_MSG_MAX];
  int n = 0;
  for (uint8_t b : wire) n = tg_framer_push(&f, b, out);
  REQUIRE(n == 37);
  CHECK(std::memcmp(out, m.data(), 37) == 0);
}
