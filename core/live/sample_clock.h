// SampleClock: when a part read its sensors, estimated from when its DATA messages reached the host.
//
// The parts sample every `period` seconds on their own clocks, unsynchronised; a message reaches the host
// after a latency that depends on the poll schedule (the host polls every poll period, each relay polls its
// outlets in turn), so arrivals are late by anything from the link's least latency to a few poll periods.
// The latency is one-sided (a message never arrives before it was sent), so the earliest arrivals say the
// most: the estimate is the lower envelope of the arrivals on the part's sample grid. Each new sample is
// placed a whole number of periods after the previous estimate, the largest number that does not put it
// after its arrival (with a tolerance for arrivals a little earlier than the envelope); an arrival earlier
// than that grid point moves the envelope down to it, a later one lets it rise by at most `drift` of a
// period per period (a part whose clock runs slow). The estimate is so as steady as the least latency of
// the link, not as its jitter. Ambiguous by nature when the jitter nears a whole period: arrivals that
// spread over more than 3/4 of a period (with the tolerance below) can be counted a period off.
// After a silence of `resync_after` seconds the estimate restarts from the arrival.
#pragma once

namespace tangible {

struct SampleClockOptions {
  double period = 0.02;       // seconds between two samples of a part (firmware TG_DATA_PERIOD_MS)
  double latency = 0.0;       // seconds from sampling to the earliest arrivals at the host, subtracted
  double drift = 0.002;       // fraction of a period the envelope may rise per period (a slow part clock)
  double resync_after = 0.1;  // seconds of silence after which the phase is not trusted
};

class SampleClock {
 public:
  explicit SampleClock(SampleClockOptions options = {}) : options_(options) {}

  // A new sample arrived at host time `arrival` (seconds, not decreasing). Returns its estimated sample
  // time (host seconds): increasing; at most `arrival - latency`, except that it is kept at least half a
  // period after the previous estimate where that is still at most `arrival` (and just after it when two
  // samples arrive at once); spaced by whole periods up to the envelope's moves.
  double on_sample(double arrival);
  void reset() { started_ = false; }
  bool started() const { return started_; }
  double last() const { return last_; }  // estimate of the newest sample, host seconds

 private:
  SampleClockOptions options_;
  bool started_ = false;
  double last_ = 0.0;
  double last_arrival_ = 0.0;
  // How late after the envelope arrivals come (seconds): a slowly decaying maximum of the accepted
  // deviations. An arrival that would be later than that by more than kGuard periods is taken as an early
  // one of the next grid point instead (a poll-quantised latency that dropped by a poll).
  double spread_ = 0.0;
};

}  // namespace tangible
