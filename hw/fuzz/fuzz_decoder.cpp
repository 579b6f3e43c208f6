// libFuzzer harness of the host decoder (FrameDecoder through HostLink: framing, checks, counters,
// topology, snapshots). Build: clang, -DTANGIBLE_FUZZ=ON (target fuzz_decoder). Invariants, besides no
// crash / no sanitizer report:
//   * every accepted message passes tg_check again and round-trips through parse_message;
//   * a recovered sample (version 3 or 2) comes just before its carrier: a DATA message of the same creator whose
//     sample number is one more and whose previous sample is the recovered one;
//   * the accepted messages do not depend on how the bytes were split into reads (byte by byte vs. in
//     chunks; the recovered samples may, since a read's time decides whether two messages are continuous).
#include <cstdint>
#include <cstring>
#include <vector>

#include "hw/frame_decoder.h"
#include "hw/host_link.h"

using namespace tangible::hw;

namespace {

// Keeps the accepted messages of `batch` in `out`, checking each recovered sample against its carrier.
void take(const std::vector<Message>& batch, std::vector<Message>& out) {
  for (size_t i = 0; i < batch.size(); ++i) {
    const Message& m = batch[i];
    if (!m.recovered) {
      out.push_back(m);
      continue;
    }
    if (i + 1 >= batch.size()) __builtin_trap();
    const Message& c = batch[i + 1];
    if (c.recovered || c.kind != MessageKind::kData || c.creator != m.creator ||
        c.sample != static_cast<uint16_t>(m.sample + 1u) || c.prev_raw != m.raw_angles || c.prev_age_ms == 0 ||
        m.time > c.time + 1e-6)  // at its own time: before the carrier (1 us after the previous sample at most)
      __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0] % 64;  // first byte: read size of the chunked pass
  ++data;
  --size;
  HostLink chunked;
  std::vector<Message> a;
  double t = 0;
  for (size_t i = 0; i < size; i += chunk) {
    const size_t n = std::min(chunk, size - i);
    const std::vector<Message>& batch = chunked.feed(data + i, n, t);
    for (const Message& m : batch) {
      if (tg_check(m.bytes.data(), m.length) != TG_OK) __builtin_trap();
      const Message again = parse_message(m.bytes.data(), m.length, t);
      if (again.creator != m.creator || again.seq != m.seq || again.parent != m.parent) __builtin_trap();
    }
    take(batch, a);
    chunked.tick(t);
    t += 0.37;  // long enough apart that detaches happen too
  }
  const DeviceState s = chunked.snapshot(t);
  if (s.totals.accepted != a.size()) __builtin_trap();

  FrameDecoder bytewise;
  std::vector<Message> b;
  std::vector<Message> batch;
  for (size_t i = 0; i < size; ++i) {
    batch.clear();
    bytewise.feed(data + i, 1, 0.0, batch);
    take(batch, b);
  }
  if (a.size() != b.size()) __builtin_trap();
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].length != b[i].length || std::memcmp(a[i].bytes.data(), b[i].bytes.data(), a[i].length) != 0)
      __builtin_trap();
  return 0;
}
