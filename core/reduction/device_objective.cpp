#include "core/reduction/device_objective.h"

namespace tangible {

double DeviceObjective::total(const std::vector<uint8_t>& driven) const {
  double e = 0.0;
  for (const SampleTargets& t : samples) e += fit_pose(*skeleton, *model, t, driven, fit).objective;
  return e;
}

std::vector<double> DeviceObjective::totals(const std::vector<std::vector<uint8_t>>& sets) const {
  std::vector<double> out(sets.size(), 0.0);
  auto one = [&](int i) {
    if (!cancelled()) out[i] = total(sets[i]);
  };
  if (pool)
    pool->parallel_for(static_cast<int>(sets.size()), one);
  else
    for (int i = 0; i < static_cast<int>(sets.size()); ++i) one(i);
  return out;
}

}  // namespace tangible
