#include "core/live/sample_clock.h"

#include <algorithm>
#include <cmath>

namespace tangible {

namespace {

// Fraction of a period an arrival may come before the envelope's grid point and still be that sample
// (the envelope rose a little too far, or the least latency shrank).
constexpr double kEarly = 0.125;
// Margin (fraction of a period) above the learned spread before a late arrival is re-read as early.
constexpr double kGuard = 0.125;
// How fast (fraction of a period, per period) the learned spread forgets a late arrival: slowly, so
// that a run of quick arrivals does not make the next slow one look early (about 1000 periods from
// the largest spread to none).
constexpr double kSpreadDecay = 5e-4;

}  // namespace

double SampleClock::on_sample(double arrival) {
  const double p = options_.period;
  const double measured = arrival - options_.latency;
  if (!started_ || arrival - last_arrival_ > options_.resync_after) {
    started_ = true;
    last_ = measured;
    last_arrival_ = arrival;
    spread_ = (1.0 - kEarly - kGuard) * p;  // unknown yet: no arrival is re-read as early
    return last_;
  }
  // Whole periods since the previous sample (>= 1: a new message is a new sample): the latest grid point
  // not after the arrival, up to the tolerance for early arrivals.
  double periods = std::max(1.0, std::floor((measured - last_) / p + kEarly));
  double late = measured - (last_ + periods * p);
  if (late > spread_ + kGuard * p) {
    periods += 1;
    late -= p;
  }
  const double predicted = last_ + periods * p;
  double estimate = std::min(measured, predicted + periods * options_.drift * p);
  spread_ = std::max(late, spread_ - periods * kSpreadDecay * p);
  // At least half a period after the previous estimate where that is not after the arrival (a recorder
  // keeps samples that far apart), and increasing even when two samples arrive together.
  estimate = std::max(estimate, std::min(last_ + 0.5 * p, std::max(arrival, last_ + 1e-6)));
  last_ = estimate;
  last_arrival_ = arrival;
  return last_;
}

}  // namespace tangible
