// ReductionProgressView: the Reduce tab's progress, made to move only forward. The reduction's reports
// (core ReductionProgress) restart their counts in every phase and every joint/splitter round, and the error
// curve runs one nested reduction per joint count; this turns them into a phase from a fixed list that never
// goes back (joints, local search, splitters, curve), one fraction that never decreases, and the error of
// the best complete device (joints and splitters) so far, never an intermediate joints-only figure that a
// later phase raises again.
#pragma once

#include <string>

#include "core/reduction/reduction.h"

namespace tangible::app {

class ReductionProgressView {
 public:
  enum Phase { kJoints, kLocalSearch, kSplitters, kCurve, kPhaseCount };
  static const char* phase_name(int phase);  // "joints", "local search", "splitters", "curve"

  // A new job: `curve_max_joints` > 0 when the error curve (0..curve_max_joints joints) follows.
  void start(int curve_max_joints);
  // One report from the reduction (in_curve false) or from the error curve and its nested reductions
  // (in_curve true).
  void feed(const ReductionProgress& report, bool in_curve);

  int phase() const { return phase_; }          // Phase; never decreases
  float fraction() const { return fraction_; }  // 0..1 of the whole job; never decreases
  int round() const { return round_; }          // joint/splitter round of the reduction, from 1
  bool has_curve() const { return curve_max_joints_ > 0; }
  // Best complete device's objective so far; < 0 until the first round's device is complete.
  double device_error() const { return device_error_; }
  // One line about where the job is: "splitters, round 2: placing joints again on the open bones".
  std::string detail() const;

 private:
  float reduction_share() const;  // part of the bar the main reduction takes (the rest is the curve)
  int curve_max_joints_ = 0;
  int phase_ = kJoints;
  int inner_phase_ = kJoints;  // the phase the reduction (or the curve's nested one) is in, as reported
  int round_ = 1;
  int curve_done_ = 0;  // curve points finished
  float fraction_ = 0.0f;
  double device_error_ = -1.0;
};

}  // namespace tangible::app
