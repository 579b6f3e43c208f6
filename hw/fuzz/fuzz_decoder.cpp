// libFuzzer harness of the host decoder (FrameDecoder through HostLink: framing, checks, counters,
// topology, snapshots). Build: clang, -DTANGIBLE_FUZZ=ON (target fuzz_decoder). Invariants, besides no
// crash / no sanitizer report:
//   * every accepted message passes tg_check again and round-trips through parse_message;
//   * the result does not depend on how the bytes were split into reads (byte by byte vs. in chunks).
#include <cstdint>
#include <cstring>
#include <vector>

#include "hw/frame_decoder.h"
#include "hw/host_link.h"

using namespace tangible::hw;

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
    for (const Message& m : chunked.feed(data + i, n, t)) {
      if (tg_check(m.bytes.data(), m.length) != TG_OK) __builtin_trap();
      const Message again = parse_message(m.bytes.data(), m.length, t);
      if (again.creator != m.creator || again.seq != m.seq || again.parent != m.parent) __builtin_trap();
      a.push_back(m);
    }
    chunked.tick(t);
    t += 0.37;  // long enough apart that detaches happen too
  }
  const DeviceState s = chunked.snapshot(t);
  if (s.totals.accepted != a.size()) __builtin_trap();

  FrameDecoder bytewise;
  std::vector<Message> b;
  for (size_t i = 0; i < size; ++i) bytewise.feed(data + i, 1, 0.0, b);
  if (a.size() != b.size()) __builtin_trap();
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].length != b[i].length || std::memcmp(a[i].bytes.data(), b[i].bytes.data(), a[i].length) != 0)
      __builtin_trap();
  return 0;
}
