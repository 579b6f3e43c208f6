// local_search: after the greedy phase, move one joint to another bone while the total error drops
// (beyond the paper; docs/reduction.md). Best-improvement moves among bones within `radius` tree
// edges of the moved joint (0 = anywhere); ties go to the lowest (from, to) pair.
#pragma once

#include <vector>

#include "core/reduction/device_objective.h"

namespace tangible {

struct LocalSearchResult {
  std::vector<uint8_t> driven;  // #J flags after the search
  double error_before = 0.0;
  double error_after = 0.0;
  int moves = 0;                // accepted moves
  int evaluations = 0;          // candidate sets evaluated
};

// Inputs:  objective; driven #J flags; candidates #J flags of bones a joint may move to;
//          radius tree distance limit; max_moves cap on accepted moves.
LocalSearchResult local_search(const DeviceObjective& objective, const std::vector<uint8_t>& driven,
                               const std::vector<uint8_t>& candidates, int radius = 3, int max_moves = 16);

// Number of tree edges between joints a and b (-1 when in different trees).
int tree_distance(const Skeleton& skeleton, int a, int b);

}  // namespace tangible
