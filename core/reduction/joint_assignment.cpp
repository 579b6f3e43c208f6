#include "core/reduction/joint_assignment.h"

namespace tangible {

JointAssignment assign_joints_greedy(const DeviceObjective& objective, const std::vector<uint8_t>& start,
                                     const std::vector<uint8_t>& candidates, int joints,
                                     const std::function<void(int, int, double)>& progress) {
  JointAssignment out;
  out.driven = start;
  out.error_start = objective.total(out.driven);
  double current = out.error_start;
  int count = 0;
  for (uint8_t d : out.driven) count += d;
  const int n = static_cast<int>(start.size());
  const int total_steps = joints - count;
  int step = 0;
  while (count < joints && !objective.cancelled()) {
    std::vector<int> cand;
    std::vector<std::vector<uint8_t>> sets;
    for (int j = 0; j < n; ++j) {
      if (out.driven[j] || !candidates[j]) continue;
      cand.push_back(j);
      sets.push_back(out.driven);
      sets.back()[j] = 1;
    }
    if (cand.empty()) break;
    const std::vector<double> e = objective.totals(sets);
    int best = 0;
    for (int i = 1; i < static_cast<int>(cand.size()); ++i)
      if (e[i] < e[best]) best = i;
    out.driven[cand[best]] = 1;
    out.added.push_back(cand[best]);
    out.error_after.push_back(e[best]);
    current = e[best];
    ++count;
    ++step;
    if (progress) progress(step, total_steps, current);
  }
  return out;
}

}  // namespace tangible
