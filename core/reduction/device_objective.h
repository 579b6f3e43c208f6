// DeviceObjective: the total fitted error of a set of driven bones over all sample poses (the sum of
// Eq. 1 over samples, each pose fitted by pose_fit). Shared by the joint, local-search and splitter
// phases; evaluates candidate sets in parallel on a ThreadPool.
#pragma once

#include <atomic>
#include <vector>

#include "core/reduction/pose_fit.h"
#include "core/common/thread_pool.h"

namespace tangible {

struct DeviceObjective {
  const Skeleton* skeleton = nullptr;
  const ErrorModel* model = nullptr;
  std::vector<SampleTargets> samples;  // one per sample pose
  PoseFitOptions fit;
  ThreadPool* pool = nullptr;          // may be null: serial
  const std::atomic<bool>* cancel = nullptr;

  // Sum over samples of the fitted objective for this driven set (#J flags).
  double total(const std::vector<uint8_t>& driven) const;
  // total() of each set, computed in parallel; the result does not depend on the thread count.
  std::vector<double> totals(const std::vector<std::vector<uint8_t>>& sets) const;
  bool cancelled() const { return cancel && cancel->load(); }
};

}  // namespace tangible
