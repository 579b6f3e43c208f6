// splitter_assignment: the splitter phase as an ILP (paper Eq. 2-5), solved with ilp_solver (CBC).
//
//   maximise  sum_i c_i x_i                          (2)  c_i = gain of candidate i (+ tiny tie-break)
//   s.t.      sum_{i of type t} x_i <= count_t        (3)  never exceed the kit
//             sum_{i at node n} x_i <= 1              (4)
//             sum_{i at n_c} x_i <= sum_{k at n_p covering the branch to n_c} x_k   (5)
//
// Gain of a candidate = sum over the branches it covers of that branch's gain: how much the total
// error rises when the branch's driven bones (down to the next branching node) go rigid. Ties prefer
// phantoms, then splitters with the lower mean outlet angle. Branches left uncovered lose every driven
// bone in their subtree.
#pragma once

#include <vector>

#include "core/device/kit.h"
#include "core/common/result.h"
#include "core/rig/skeleton.h"
#include "core/reduction/splitter_candidates.h"

namespace tangible {

struct SplitterAssignment {
  std::vector<int> chosen;         // per branching node: candidate index, or -1
  std::vector<uint8_t> driven;     // #J flags after pruning uncovered branches
  std::vector<int> pruned;         // child joints of the pruned branches
  int variables = 0, rows = 0;     // ILP size
  double objective = 0.0;          // ILP objective
  bool optimal = false;
};

// Inputs: skeleton; nodes and candidates (gains filled in); kit; driven #J flags before pruning.
Result<SplitterAssignment> assign_splitters(const Skeleton& skeleton, const std::vector<BranchingNode>& nodes,
                                            const std::vector<SplitterCandidate>& candidates, const Kit& kit,
                                            const std::vector<uint8_t>& driven);

// Checks an assignment against (3), (4), (5); returns "" when it holds, else what is violated.
std::string check_splitter_assignment(const std::vector<BranchingNode>& nodes,
                                      const std::vector<SplitterCandidate>& candidates, const Kit& kit,
                                      const std::vector<int>& chosen);

}  // namespace tangible
