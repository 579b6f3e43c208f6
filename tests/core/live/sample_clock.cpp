#include "core/live/sample_clock.h"

#include <cmath>
#include <random>
#include <vector>

#include "test_support.h"

using namespace tangible;

TEST_CASE("sample clock: first sample, resync after silence, never after the arrival", "[sample_clock]") {
  SampleClockOptions o;
  o.period = 0.02;
  o.latency = 0.0025;
  SampleClock c(o);
  CHECK_FALSE(c.started());
  CHECK(c.on_sample(1.0) == Approx(0.9975));
  CHECK(c.started());
  // A silence longer than resync_after restarts from the arrival.
  CHECK(c.on_sample(1.5) == Approx(1.4975));
  // Two samples in one batch still get increasing times.
  const double a = c.on_sample(1.52), b = c.on_sample(1.52);
  CHECK(b > a);
  c.reset();
  CHECK_FALSE(c.started());
}

TEST_CASE("sample clock: arrival jitter of a few polls is smoothed to the part's period", "[sample_clock]") {
  SampleClock c;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> polls(0, 3);  // 0..15 ms of relay latency, in 5 ms poll steps
  const double phase = 0.0137;
  std::vector<double> raw, smoothed;  // offsets from the true sample time, after the first 50
  double previous = -1;
  for (int k = 0; k < 500; ++k) {
    const double sampled = phase + 0.02 * k;
    if (k % 37 == 5) continue;  // a lost message
    const double arrival = std::ceil((sampled + 0.005 * polls(rng)) / 0.005) * 0.005;
    const double t = c.on_sample(arrival);
    CHECK(t <= arrival);
    CHECK(t > previous);
    previous = t;
    if (k > 50) raw.push_back(arrival - sampled), smoothed.push_back(t - sampled);
  }
  // A constant latency is harmless (every part has about the same): compare the spread around the mean.
  auto spread = [](const std::vector<double>& v) {
    double mean = 0, worst = 0;
    for (double x : v) mean += x / v.size();
    for (double x : v) worst = std::max(worst, std::abs(x - mean));
    return worst;
  };
  const double worst_raw = spread(raw), worst = spread(smoothed);
  INFO(worst_raw << " " << worst);
  CHECK(worst < 0.5 * worst_raw);
}

TEST_CASE("sample clock: a part clock slower than nominal stays on whole periods", "[sample_clock]") {
  // The part's period is 0.2% longer than `period` (the envelope rises by up to `drift` per period to
  // follow it); up to one poll of relay latency, arrivals on the 5 ms poll grid, a message lost now and then.
  for (unsigned seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    SampleClock c;
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> polls(0, 1);
    double previous_time = 0, previous_sampled = 0;
    int slips = 0;
    for (int k = 0; k < 1000; ++k) {
      const double sampled = 0.0071 * seed + 0.02 * 1.002 * k;
      if (k % 29 == 7) continue;
      const double arrival = std::ceil((sampled + 0.005 * polls(rng)) / 0.005) * 0.005;
      const double t = c.on_sample(arrival);
      CHECK(t <= arrival);
      // After the first samples every spacing is the true number of periods (no slip of a whole period).
      if (k > 20)
        slips += std::round((t - previous_time) / 0.02) != std::round((sampled - previous_sampled) / 0.02);
      previous_time = t;
      previous_sampled = sampled;
    }
    CHECK(slips == 0);
  }
}
