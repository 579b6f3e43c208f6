#include "core/reduction/ilp_solver.h"

#include "test_support.h"

using namespace tangible;

TEST_CASE("ilp_solver: malformed problems are errors", "[ilp_solver]") {
  IlpProblem p;
  p.objective = {1.0, 2.0};
  p.rows.push_back({{0, 5}, {1.0, 1.0}, 1.0});
  Result<IlpSolution> s = solve_binary_ilp(p);
  REQUIRE_FALSE(s);
  CHECK(s.error() == "ILP row 0: variable 5 out of range (2 variables)");
  p.rows[0] = {{0, 1}, {1.0}, 1.0};
  CHECK(solve_binary_ilp(p).error() == "ILP row 0: 2 variables but 1 coefficients");
  p.rows[0] = {{0}, {1.0}, -1.0};  // x0 <= -1: infeasible
  CHECK_FALSE(solve_binary_ilp(p));
}

TEST_CASE("ilp_solver: a knapsack is solved to optimality", "[ilp_solver]") {
  IlpProblem p;
  p.objective = {10, 13, 7, 8, 4};
  p.rows.push_back({{0, 1, 2, 3, 4}, {5, 7, 4, 3, 2}, 10});
  Result<IlpSolution> s = solve_binary_ilp(p);
  REQUIRE(s);
  CHECK(s->optimal);
  CHECK(s->objective == Approx(22));  // items 0, 2 (weights 9) or 1 + 3 (10): 21; 0 + 3 + 4 = 22 (weight 10)
}
