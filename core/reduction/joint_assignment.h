// joint_assignment: the greedy joint phase (paper §3.2): add one joint at a time to the bone that lowers
// the total fitted error most, ignoring branching, until the kit's joints are used or no candidate is
// left. Ties go to the lowest joint index, so the result is deterministic.
#pragma once

#include <functional>
#include <vector>

#include "core/reduction/device_objective.h"

namespace tangible {

struct JointAssignment {
  std::vector<uint8_t> driven;      // #J flags after the phase
  std::vector<int> added;           // joints added, in order
  std::vector<double> error_after;  // total error after each addition (same size as added)
  double error_start = 0.0;         // total error of the starting set
};

// Inputs:  objective; start #J flags already driven; candidates #J flags allowed to receive a joint;
//          joints: the number of driven bones to reach; progress(done, total, current error) after
//          each candidate batch (may be empty).
JointAssignment assign_joints_greedy(const DeviceObjective& objective, const std::vector<uint8_t>& start,
                                     const std::vector<uint8_t>& candidates, int joints,
                                     const std::function<void(int, int, double)>& progress = {});

}  // namespace tangible
