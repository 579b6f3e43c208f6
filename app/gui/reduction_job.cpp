#include "app/gui/reduction_job.h"

#include <algorithm>
#include <chrono>

namespace tangible::app {

ReductionJob::~ReductionJob() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

bool ReductionJob::start(std::shared_ptr<const Rig> rig, const Kit& kit, int curve_max_joints, int max_samples) {
  if (running_) return false;
  if (thread_.joinable()) thread_.join();
  cancel_ = false;
  finished_ = false;
  running_ = true;
  {
    std::lock_guard lock(mutex_);
    progress_ = {};
    progress_.stage = "reduction";
    progress_.view.start(curve_max_joints);
    outcome_ = {};
  }
  thread_ = std::thread([this, rig = std::move(rig), kit, curve_max_joints, max_samples] {
    run(rig, kit, curve_max_joints, max_samples);
  });
  return true;
}

void ReductionJob::run(std::shared_ptr<const Rig> rig, Kit kit, int curve_max_joints, int max_samples) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ReductionOptions options;
  options.cancel = &cancel_;
  options.max_samples = std::max(max_samples, 0);
  std::string stage = "reduction";
  options.progress = [&](const ReductionProgress& p) {
    std::lock_guard lock(mutex_);
    progress_.core = p;
    progress_.view.feed(p, stage != "reduction");
    progress_.stage = stage;
    progress_.seconds = elapsed();
  };
  ReductionOutcome outcome;
  auto plan = reduce(*rig, kit, options);
  if (!plan) {
    outcome.error = cancel_ ? "cancelled" : plan.error();
  } else {
    outcome.plan = std::move(plan.value());
    if (curve_max_joints > 0 && !cancel_) {
      stage = "error curve";
      auto curve = error_curve(*rig, kit, curve_max_joints, options);
      if (curve) outcome.curve = std::move(curve.value());
      // A cancelled curve keeps the plan: the user stopped only the extra work.
    }
  }
  outcome.seconds = elapsed();
  {
    std::lock_guard lock(mutex_);
    outcome_ = std::move(outcome);
  }
  running_ = false;
  finished_ = true;
}

ReductionOutcome ReductionJob::take() {
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  finished_ = false;
  return std::move(outcome_);
}

ReductionJob::Progress ReductionJob::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

}  // namespace tangible::app
