// Host-side protocol path (issue 6): decoder throughput in MB/s on a realistic 10-part stream (clean and
// with 1% corrupted + 1% dropped bytes), and the latency from the last byte of a frame to the published
// DeviceState: in-process (decode + topology + snapshot + publish) and through a real pty with the
// reader thread (write to the master -> reader wakes, decodes, publishes -> UI thread sees it).
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "hw/device_simulator.h"
#include "hw/host_link.h"
#include "hw/pty.h"
#include "hw/serial_reader.h"
#include "hw/state_publisher.h"
#include "tests/plan_fixtures.h"

using namespace tangible;
using namespace tangible::hw;

namespace {

// `seconds` of what a 10-part device sends the host, polled every 5 ms.
std::vector<uint8_t> device_stream(double seconds, double corrupt, double drop) {
  auto d = describe_device(test::ten_part_plan());
  FaultSpec f;
  f.corrupt = corrupt;
  f.drop = drop;
  DeviceSimulator sim(*d, Motion::random(*d, 1), f);
  const auto poll = HostLink::poll_frame();
  std::vector<uint8_t> out;
  for (int step = 1; step * 0.005 <= seconds; ++step) {
    sim.host_write(poll.data(), poll.size());
    sim.advance_to(step * 0.005);
    const auto up = sim.host_read();
    out.insert(out.end(), up.begin(), up.end());
  }
  return out;
}

void BM_FrameDecoder(benchmark::State& state) {
  const bool faulty = state.range(0) != 0;
  const std::vector<uint8_t> bytes = device_stream(20.0, faulty ? 0.01 : 0, faulty ? 0.01 : 0);
  std::vector<Message> out;
  out.reserve(1 << 16);
  for (auto _ : state) {
    FrameDecoder d;
    out.clear();
    for (size_t i = 0; i < bytes.size(); i += 4096)  // the reader's chunk size
      d.feed(bytes.data() + i, std::min<size_t>(4096, bytes.size() - i), 1.0, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
  state.SetLabel(faulty ? "1% corrupt + 1% drop" : "clean");
}
BENCHMARK(BM_FrameDecoder)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_HostLinkFeed(benchmark::State& state) {  // decoder + topology + rates, per byte
  const std::vector<uint8_t> bytes = device_stream(20.0, 0, 0);
  for (auto _ : state) {
    HostLink link;
    for (size_t i = 0; i < bytes.size(); i += 4096) {
      link.feed(bytes.data() + i, std::min<size_t>(4096, bytes.size() - i), 1.0);
      link.tick(1.0);
    }
    benchmark::DoNotOptimize(link.decoder().totals().accepted);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_HostLinkFeed)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// One DATA frame of a 10-part device (the link already knows all parts): feed its bytes, then tick,
// snapshot and publish; the time until the UI side can read the new state.
void BM_LatencyInProcess(benchmark::State& state) {
  const std::vector<uint8_t> warm = device_stream(1.0, 0, 0);
  HostLink link;
  link.feed(warm.data(), warm.size(), 0.0);
  StatePublisher pub;
  uint16_t seq = 1000;
  tg_data_info data{};
  for (int i = 0; i < 4; ++i) data.raw[i] = data.prev_raw[i] = static_cast<uint16_t>(i + 1);
  data.prev_age_ms = 20;
  for (auto _ : state) {
    uint8_t m[TG_MSG_MAX], enc[TG_FRAME_MAX];
    data.sample = seq;
    const size_t n = tg_build_data(m, 0x1234u, seq++, &data);
    tg_fill_link(m, n, 0x99u, 0);
    const size_t e = tg_wire_frame(m, n, enc);  // COBS, the parity, the delimiter (protocol version 2)
    const auto t0 = std::chrono::steady_clock::now();
    link.feed(enc, e, 1.0);
    link.tick(1.0);
    pub.publish(std::make_shared<DeviceState>(link.snapshot(1.0)));
    const auto seen = pub.latest();
    const auto t1 = std::chrono::steady_clock::now();
    if (!seen->find(0x1234u)) state.SkipWithError("state not published");
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
  }
}
BENCHMARK(BM_LatencyInProcess)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// Through a real pty and the reader thread.
void BM_LatencyPty(benchmark::State& state) {
  auto pty = Pty::open();
  if (!pty) {
    state.SkipWithError(pty.error().c_str());
    return;
  }
  const std::string path = pty->slave_path();
  SerialReader reader([path] { return open_serial_port(path, kDeviceBaud); });
  reader.start();
  while (!reader.status().connected) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  uint16_t seq = 0;
  tg_data_info data{};
  for (int i = 0; i < 4; ++i) data.raw[i] = data.prev_raw[i] = static_cast<uint16_t>(i + 5);
  data.prev_age_ms = 20;
  uint8_t sink[4096];
  for (auto _ : state) {
    while (pty->read(sink, sizeof sink, 0).value() > 0) {
    }  // the reader's polls
    uint8_t m[TG_MSG_MAX], enc[TG_FRAME_MAX];
    const uint16_t want = seq++;
    data.sample = want;
    const size_t n = tg_build_data(m, 0x4242u, want, &data);
    const size_t e = tg_wire_frame(m, n, enc);
    const auto t0 = std::chrono::steady_clock::now();
    if (!pty->write(enc, e)) state.SkipWithError("pty write");
    for (;;) {
      const auto s = reader.latest();
      const PartState* p = s->find(0x4242u);
      if (p && p->data_seq == want && p->has_angles) break;
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(1)) {
        state.SkipWithError("frame never published");
        break;
      }
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  reader.stop();
}
BENCHMARK(BM_LatencyPty)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(2000)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
