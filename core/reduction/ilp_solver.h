// ilp_solver: a small 0-1 integer linear program interface (CBC behind it, in ilp_solver.cpp only).
//
//   maximise  c^T x   subject to  sum_k a_rk x_k <= b_r  for every row r,  x in {0, 1}^n.
#pragma once

#include <vector>

#include "core/common/result.h"

namespace tangible {

struct IlpRow {
  std::vector<int> vars;       // variable indices (distinct)
  std::vector<double> coefs;   // same size
  double upper = 0.0;          // b_r
};

struct IlpProblem {
  std::vector<double> objective;  // c, one per variable
  std::vector<IlpRow> rows;
  double time_limit_seconds = 20.0;
};

struct IlpSolution {
  std::vector<uint8_t> x;  // 0/1 per variable
  double objective = 0.0;
  bool optimal = false;    // proven optimal (false: best found within the time limit)
};

// Errors: malformed problem (index out of range, size mismatch) or no feasible point found.
Result<IlpSolution> solve_binary_ilp(const IlpProblem& problem);

}  // namespace tangible
