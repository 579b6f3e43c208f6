#include "core/reduction/splitter_assignment.h"

#include <cmath>
#include <string>
#include <numbers>

#include "core/reduction/ilp_solver.h"

namespace tangible {

std::string check_splitter_assignment(const std::vector<BranchingNode>& nodes,
                                      const std::vector<SplitterCandidate>& candidates, const Kit& kit,
                                      const std::vector<int>& chosen) {
  if (chosen.size() != nodes.size()) return "one choice per branching node expected";
  std::vector<int> used(kit.splitters.size(), 0);
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (chosen[n] < 0) continue;
    const SplitterCandidate& c = candidates.at(chosen[n]);
    if (c.node != static_cast<int>(n)) return "node " + std::to_string(n) + " holds another node's candidate";
    if (c.type >= 0) ++used[c.type];
    const BranchingNode& b = nodes[n];
    if (b.parent >= 0) {
      const int pc = chosen[b.parent];
      if (pc < 0 || candidates[pc].outlet_of_branch[b.parent_branch] < 0)
        return "node " + std::to_string(n) + " sits on a branch its parent does not cover (Eq. 5)";
    }
  }
  for (size_t t = 0; t < used.size(); ++t)
    if (used[t] > kit.splitters[t].count)
      return "splitter type " + kit.splitters[t].name + " used " + std::to_string(used[t]) + " times, kit has " +
             std::to_string(kit.splitters[t].count) + " (Eq. 3)";
  return "";
}

Result<SplitterAssignment> assign_splitters(const Skeleton& sk, const std::vector<BranchingNode>& nodes,
                                            const std::vector<SplitterCandidate>& cands, const Kit& kit,
                                            const std::vector<uint8_t>& driven) {
  SplitterAssignment out;
  out.chosen.assign(nodes.size(), -1);
  out.driven = driven;
  if (nodes.empty()) {
    out.optimal = true;
    return out;
  }
  IlpProblem p;
  double scale = 0.0;
  for (const SplitterCandidate& c : cands) scale = std::max(scale, c.gain);
  const double tie = 1e-7 * (scale > 0.0 ? scale : 1.0);
  for (const SplitterCandidate& c : cands) {
    const double bonus = c.type < 0 ? tie : 0.5 * tie * (1.0 - c.mean_angle / std::numbers::pi);
    p.objective.push_back(std::max(0.0, c.gain) + bonus);
  }
  // (3) per splitter type.
  for (int t = 0; t < static_cast<int>(kit.splitters.size()); ++t) {
    IlpRow row;
    for (int i = 0; i < static_cast<int>(cands.size()); ++i)
      if (cands[i].type == t) row.vars.push_back(i), row.coefs.push_back(1.0);
    row.upper = kit.splitters[t].count;
    if (!row.vars.empty()) p.rows.push_back(row);
  }
  // (4) per node, (5) per nested node.
  for (int n = 0; n < static_cast<int>(nodes.size()); ++n) {
    IlpRow one, nest;
    for (int i = 0; i < static_cast<int>(cands.size()); ++i)
      if (cands[i].node == n) {
        one.vars.push_back(i), one.coefs.push_back(1.0);
        nest.vars.push_back(i), nest.coefs.push_back(1.0);
      }
    one.upper = 1.0;
    if (!one.vars.empty()) p.rows.push_back(one);
    const BranchingNode& b = nodes[n];
    if (b.parent >= 0 && !nest.vars.empty()) {
      for (int i = 0; i < static_cast<int>(cands.size()); ++i)
        if (cands[i].node == b.parent && cands[i].outlet_of_branch[b.parent_branch] >= 0)
          nest.vars.push_back(i), nest.coefs.push_back(-1.0);
      nest.upper = 0.0;
      p.rows.push_back(nest);
    }
  }
  out.variables = static_cast<int>(p.objective.size());
  out.rows = static_cast<int>(p.rows.size());
  Result<IlpSolution> sol = solve_binary_ilp(p);
  if (!sol) return Error{sol.error()};
  out.objective = sol->objective;
  out.optimal = sol->optimal;
  for (int i = 0; i < static_cast<int>(cands.size()); ++i)
    if (sol->x[i]) out.chosen[cands[i].node] = i;
  const std::string bad = check_splitter_assignment(nodes, cands, kit, out.chosen);
  if (!bad.empty()) return Error{"splitter ILP: " + bad};
  // Prune uncovered branches (whole subtrees).
  const auto children = sk.children();
  for (int n = 0; n < static_cast<int>(nodes.size()); ++n) {
    const int ci = out.chosen[n];
    for (int b = 0; b < static_cast<int>(nodes[n].branches.size()); ++b) {
      if (ci >= 0 && cands[ci].outlet_of_branch[b] >= 0) continue;
      const int root = nodes[n].branches[b];
      out.pruned.push_back(root);
      std::vector<int> stack{root};
      while (!stack.empty()) {
        const int x = stack.back();
        stack.pop_back();
        out.driven[x] = 0;
        for (int y : children[x]) stack.push_back(y);
      }
    }
  }
  return out;
}

}  // namespace tangible
