// ReductionJob: core::reduce (and optionally core::error_curve) on a background thread, so the window stays
// responsive. The UI thread starts it, polls progress() each frame, may cancel(), and takes the result once
// finished() is true. The job owns copies of its inputs.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/gui/reduction_progress_view.h"
#include "core/device/kit.h"
#include "core/device/plan.h"
#include "core/reduction/reduction.h"
#include "core/rig/rig.h"

namespace tangible::app {

struct ReductionOutcome {
  std::optional<Plan> plan;
  std::vector<CurvePoint> curve;  // empty when not asked for or cancelled
  std::string error;              // non-empty when the reduction failed or was cancelled
  double seconds = 0.0;
};

class ReductionJob {
 public:
  ~ReductionJob();
  // `curve_max_joints` > 0 also computes the error-versus-joints curve for 0..curve_max_joints joints.
  // `max_samples`: sample poses the reduction uses at most (ReductionOptions::max_samples; 0 = all).
  // Starting while running is refused (returns false).
  bool start(std::shared_ptr<const Rig> rig, const Kit& kit, int curve_max_joints, int max_samples = 64);
  void cancel() { cancel_ = true; }
  bool running() const { return running_; }
  bool finished() const { return finished_; }
  // The result once finished(); resets the job to idle.
  ReductionOutcome take();

  // Latest progress (copied under a lock); `stage` is "reduction" or "error curve"; `view` is what the tab
  // shows (phases and a fraction that only move forward).
  struct Progress {
    ReductionProgress core;
    ReductionProgressView view;
    std::string stage;
    double seconds = 0.0;
  };
  Progress progress() const;

 private:
  void run(std::shared_ptr<const Rig> rig, Kit kit, int curve_max_joints, int max_samples);
  std::thread thread_;
  std::atomic<bool> cancel_{false}, running_{false}, finished_{false};
  mutable std::mutex mutex_;
  Progress progress_;
  ReductionOutcome outcome_;
};

}  // namespace tangible::app
