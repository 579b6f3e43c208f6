#include "core/reduction/ilp_solver.h"

#include <cmath>
#include <string>

#include <coin/Cbc_C_Interface.h>

namespace tangible {

Result<IlpSolution> solve_binary_ilp(const IlpProblem& problem) {
  const int n = static_cast<int>(problem.objective.size());
  const int m = static_cast<int>(problem.rows.size());
  for (int r = 0; r < m; ++r) {
    const IlpRow& row = problem.rows[r];
    if (row.vars.size() != row.coefs.size())
      return Error{"ILP row " + std::to_string(r) + ": " + std::to_string(row.vars.size()) + " variables but " +
                   std::to_string(row.coefs.size()) + " coefficients"};
    for (int v : row.vars)
      if (v < 0 || v >= n)
        return Error{"ILP row " + std::to_string(r) + ": variable " + std::to_string(v) + " out of range (" +
                     std::to_string(n) + " variables)"};
  }
  IlpSolution sol;
  sol.x.assign(n, 0);
  if (n == 0) {
    sol.optimal = true;
    return sol;
  }
  // Column-compressed matrix.
  std::vector<std::vector<std::pair<int, double>>> cols(n);
  for (int r = 0; r < m; ++r)
    for (size_t k = 0; k < problem.rows[r].vars.size(); ++k)
      cols[problem.rows[r].vars[k]].push_back({r, problem.rows[r].coefs[k]});
  std::vector<CoinBigIndex> start(n + 1, 0);
  std::vector<int> index;
  std::vector<double> value;
  for (int c = 0; c < n; ++c) {
    for (auto [r, v] : cols[c]) index.push_back(r), value.push_back(v);
    start[c + 1] = static_cast<CoinBigIndex>(index.size());
  }
  std::vector<double> collb(n, 0.0), colub(n, 1.0), rowlb(m, -1e30), rowub(m);
  for (int r = 0; r < m; ++r) rowub[r] = problem.rows[r].upper;

  Cbc_Model* model = Cbc_newModel();
  Cbc_loadProblem(model, n, m, start.data(), index.empty() ? nullptr : index.data(),
                  value.empty() ? nullptr : value.data(), collb.data(), colub.data(), problem.objective.data(),
                  m ? rowlb.data() : nullptr, m ? rowub.data() : nullptr);
  for (int c = 0; c < n; ++c) Cbc_setInteger(model, c);
  Cbc_setObjSense(model, -1.0);  // maximise
  Cbc_setLogLevel(model, 0);
  Cbc_setMaximumSeconds(model, problem.time_limit_seconds);
  Cbc_solve(model);
  const double* x = Cbc_getColSolution(model);
  const bool infeasible = Cbc_isProvenInfeasible(model);
  sol.optimal = Cbc_isProvenOptimal(model);
  if (infeasible || x == nullptr) {
    Cbc_deleteModel(model);
    return Error{"ILP: no feasible solution"};
  }
  for (int c = 0; c < n; ++c) sol.x[c] = x[c] > 0.5 ? 1 : 0;
  Cbc_deleteModel(model);
  // Check the rounded point against every row (CBC works in floating point).
  sol.objective = 0.0;
  for (int c = 0; c < n; ++c) sol.objective += sol.x[c] * problem.objective[c];
  for (int r = 0; r < m; ++r) {
    double lhs = 0.0;
    for (size_t k = 0; k < problem.rows[r].vars.size(); ++k) lhs += problem.rows[r].coefs[k] * sol.x[problem.rows[r].vars[k]];
    if (lhs > problem.rows[r].upper + 1e-6) return Error{"ILP: solver returned a point violating row " + std::to_string(r)};
  }
  return sol;
}

}  // namespace tangible
