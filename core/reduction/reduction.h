// reduction: designs the device for a rig and a kit (paper §3.2, appendix B; docs/reduction.md).
//
// Phases, alternated until the kit's joints are placed and every branching of the device has a
// splitter (or nothing changes any more): the greedy joint phase (joint_assignment.h), a local search
// that moves joints while the error drops (local_search.h), the splitter phase as an ILP
// (splitter_assignment.h) which may drop branches; dropped branches are closed and their joints are
// placed again (closed branches are reopened once if joints are left with no open bone). The best
// complete device over the rounds is kept. The result never uses more joints or splitters than the kit.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/device/kit.h"
#include "core/device/plan.h"
#include "core/reduction/pose_error.h"
#include "core/reduction/pose_fit.h"
#include "core/common/result.h"
#include "core/rig/rig.h"

namespace tangible {

struct ReductionProgress {
  int done = 0, total = 0;     // candidate evaluations done / planned in the current phase
  double current_error = 0.0;  // best total objective so far
  std::string phase;           // "joints", "local search", "splitters", "done"; error_curve: "curve"
  int round = 0;               // joint/splitter alternation round, from 1 (0 in "done" and "curve")
  double device_error = -1.0;  // objective of the best complete device (joints and splitters) so far;
                               // < 0 until the first round's device is complete; in "done" the plan's
                               // error_total
};

struct ReductionOptions {
  int threads = 0;  // 0 = one per hardware thread
  std::function<void(const ReductionProgress&)> progress;  // called on the calling thread
  const std::atomic<bool>* cancel = nullptr;               // set to stop early (reduce returns an error)
  ErrorModelOptions error;       // markers and satellite roots (pose_error.h)
  PoseFitOptions fit;            // Gauss-Newton for the plan's samples: Eq. (15) as in the paper
  PoseFitOptions search_fit = {12, 1e-3, 1e-12, false};  // looser, for ranking candidates in the search
  int max_samples = 64;          // sample poses used (farthest-point subset, deterministic); 0 = all
  bool local_search = true;
  int local_search_radius = 3;   // tree edges a joint may move per step (0 = anywhere)
  double max_splitter_angle_deg = 60.0;
  int max_rounds = 6;            // joint/splitter alternations
};

// The plan's samples are fitted within the kit joint's angles and end stops (Kit::joint, joint_reach.h), so
// every PlanSample::device_rotations entry of a joint part is a rotation the part takes; the search that
// places joints and splitters ranks candidates without them (the part frames are known only at the end).
// Errors: no joints, no sample poses, a kit with negative counts or invalid end stops (check_joint_type),
// cancellation.
Result<Plan> reduce(const Rig& rig, const Kit& kit, const ReductionOptions& options);

struct CurvePoint {
  int joints = 0;
  double error = 0.0;           // total objective of the full reduction with this many joints
  double ratio = 0.0;           // error / all-rigid error
  double position_ratio = 0.0;  // checker's position error, device / rigid (RMS over samples)
  double greedy_ratio = 0.0;    // joints only, branching ignored (the paper's Fig. 7 setting)
};

// Error versus number of joints (0..max_joints) with the kit's splitters.
Result<std::vector<CurvePoint>> error_curve(const Rig& rig, const Kit& kit, int max_joints,
                                            const ReductionOptions& options);

// Indices of the sample poses a reduction uses (all, or a farthest-point subset of max_samples).
std::vector<int> select_samples(const Rig& rig, int max_samples);

}  // namespace tangible
