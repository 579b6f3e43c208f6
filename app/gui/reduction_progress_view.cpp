#include "app/gui/reduction_progress_view.h"

#include <algorithm>

namespace tangible::app {

namespace {

// Where each phase of one reduction starts on its share of the bar, and where the next starts: the greedy
// joint phase is most of the work, the local search and the splitter ILP less.
constexpr float kPhaseStart[] = {0.0f, 0.6f, 0.8f, 1.0f};

// Fraction of one reduction reached by `report` (its phase and its done/total count).
float within_reduction(int phase, const ReductionProgress& report) {
  if (phase >= ReductionProgressView::kCurve) return 1.0f;
  const float f =
      report.total > 0 ? static_cast<float>(report.done) / static_cast<float>(report.total) : 1.0f;
  return kPhaseStart[phase] + (kPhaseStart[phase + 1] - kPhaseStart[phase]) * std::clamp(f, 0.0f, 1.0f);
}

int phase_of(const std::string& name) {
  if (name == "joints") return ReductionProgressView::kJoints;
  if (name == "local search") return ReductionProgressView::kLocalSearch;
  if (name == "splitters") return ReductionProgressView::kSplitters;
  return -1;  // "done", "curve" and anything new
}

}  // namespace

const char* ReductionProgressView::phase_name(int phase) {
  static const char* const kNames[kPhaseCount] = {"joints", "local search", "splitters", "curve"};
  return phase >= 0 && phase < kPhaseCount ? kNames[phase] : "";
}

void ReductionProgressView::start(int curve_max_joints) {
  *this = ReductionProgressView{}, curve_max_joints_ = std::max(curve_max_joints, 0);
}

float ReductionProgressView::reduction_share() const {
  // The curve runs curve_max_joints + 1 reductions, most of them smaller than the main one.
  return has_curve() ? 1.0f / (1.0f + 0.5f * static_cast<float>(curve_max_joints_ + 1)) : 1.0f;
}

void ReductionProgressView::feed(const ReductionProgress& report, bool in_curve) {
  const float share = reduction_share();
  float reached = 0.0f;
  if (!in_curve) {
    const int p = phase_of(report.phase);
    if (report.phase == "done") {
      reached = share;
      phase_ = std::max(phase_, static_cast<int>(kSplitters));
      if (report.device_error >= 0) device_error_ = report.device_error;
    } else if (p >= 0) {
      inner_phase_ = p;
      round_ = std::max(round_, report.round);
      phase_ = std::max(phase_, p);
      // Later rounds revisit joints and splitters: the bar holds where the first round got to.
      reached = share * within_reduction(p, report);
      if (report.device_error >= 0) device_error_ = report.device_error;
    }
  } else {
    phase_ = kCurve;
    inner_phase_ = kCurve;
    const float per_point = (1.0f - share) / static_cast<float>(curve_max_joints_ + 1);
    if (report.phase == "curve") {
      curve_done_ = std::max(curve_done_, report.done + 1);
      reached = share + per_point * static_cast<float>(curve_done_);
    } else {
      const int p = phase_of(report.phase);
      const float inner = p >= 0 ? within_reduction(p, report) : 1.0f;
      reached = share + per_point * (static_cast<float>(curve_done_) + inner);
    }
  }
  fraction_ = std::clamp(std::max(fraction_, reached), 0.0f, 1.0f);
}

std::string ReductionProgressView::detail() const {
  if (phase_ == kCurve)
    return "error curve: " + std::to_string(curve_done_) + " of " + std::to_string(curve_max_joints_ + 1) +
           " joint counts reduced";
  std::string s = phase_name(phase_);
  if (round_ > 1) {
    s += ", round " + std::to_string(round_);
    s += inner_phase_ == kSplitters ? ": splitters again" : ": placing joints again on the open bones";
  }
  return s;
}

}  // namespace tangible::app
