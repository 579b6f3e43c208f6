// StatePublisher: a UI thread reading while the reader thread publishes never sees a torn state.
#include "hw/state_publisher.h"

#include <atomic>
#include <thread>

#include "test_support.h"

using namespace tangible::hw;

TEST_CASE("state publisher: no torn states, versions never go back", "[hw][publisher]") {
  StatePublisher pub;
  CHECK(pub.latest() != nullptr);  // an empty state before the first publication
  CHECK(pub.latest()->parts.empty());
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (uint64_t v = 1; v <= 20000; ++v) {
      auto s = std::make_shared<DeviceState>();
      s->version = v;
      s->parts.resize(10);
      for (PartState& p : s->parts) {
        p.data_seq = static_cast<uint16_t>(v);
        p.raw_angles = {static_cast<uint16_t>(v), static_cast<uint16_t>(v), static_cast<uint16_t>(v),
                        static_cast<uint16_t>(v)};
      }
      pub.publish(std::move(s));
    }
    done = true;
  });
  uint64_t last = 0, reads = 0, torn = 0, backwards = 0;
  while (!done) {
    const auto s = pub.latest();
    ++reads;
    backwards += s->version < last;
    last = s->version;
    for (const PartState& p : s->parts)
      torn += p.data_seq != static_cast<uint16_t>(s->version) ||
              p.raw_angles[3] != static_cast<uint16_t>(s->version);
  }
  writer.join();
  CHECK(reads > 0);
  CHECK(torn == 0);
  CHECK(backwards == 0);
  CHECK(pub.latest()->version == 20000);
}
