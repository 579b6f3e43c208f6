#include "core/reduction/splitter_assignment.h"

#include <functional>
#include <numbers>
#include <random>

#include "core/reduction/bone_frames.h"
#include "core/reduction/ilp_solver.h"
#include "core/rig/transform.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("splitter_assignment: ILP solutions respect every constraint and the kit",
          "[splitter_assignment]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Rig rig = test::make_branching_rig(1, seed);
    const Skeleton& sk = rig.skeleton;
    std::vector<uint8_t> driven(sk.joint_count(), 1);
    driven[0] = 0;
    const BoneFrames frames = bone_frames(sk);
    const std::vector<BranchingNode> nodes = find_branching_nodes(sk, frames, driven, 0);
    REQUIRE(nodes.size() == 2);  // root (3 branches) and the head (2 branches)
    for (const Kit& kit : {test::kit_with_splitters(8, 0, 0, 0), test::kit_with_splitters(8, 1, 1, 1),
                           test::kit_with_splitters(8, 0, 1, 0), test::kit_with_splitters(8, 2, 2, 2)}) {
      std::vector<SplitterCandidate> cands = splitter_candidates(nodes, kit, 60.0 * std::numbers::pi / 180.0);
      std::vector<double> branch_gain;
      for (SplitterCandidate& c : cands) c.gain = 0.0;
      std::vector<std::vector<double>> g(nodes.size());
      for (size_t n = 0; n < nodes.size(); ++n)
        for (size_t b = 0; b < nodes[n].branches.size(); ++b) g[n].push_back(u(rng));
      for (SplitterCandidate& c : cands)
        for (size_t b = 0; b < c.outlet_of_branch.size(); ++b)
          if (c.outlet_of_branch[b] >= 0) c.gain += g[c.node][b];
      Result<SplitterAssignment> a = assign_splitters(sk, nodes, cands, kit, driven);
      REQUIRE(a);
      CHECK(check_splitter_assignment(nodes, cands, kit, a->chosen).empty());
      // Brute force over all choices (one candidate or none per node) for the true optimum.
      double best = -1.0;
      std::vector<int> choice(nodes.size(), -1);
      std::function<void(size_t)> rec = [&](size_t n) {
        if (n == nodes.size()) {
          if (!check_splitter_assignment(nodes, cands, kit, choice).empty()) return;
          double v = 0.0;
          for (int ci : choice)
            if (ci >= 0) v += cands[ci].gain;
          best = std::max(best, v);
          return;
        }
        choice[n] = -1;
        rec(n + 1);
        for (int i = 0; i < static_cast<int>(cands.size()); ++i)
          if (cands[i].node == static_cast<int>(n)) choice[n] = i, rec(n + 1);
        choice[n] = -1;
      };
      rec(0);
      double got = 0.0;
      for (int ci : a->chosen)
        if (ci >= 0) got += cands[ci].gain;
      CHECK(got == Approx(best).epsilon(1e-6));
      // Pruned bones are exactly those of uncovered branches.
      for (int j = 0; j < sk.joint_count(); ++j)
        if (a->driven[j]) CHECK(driven[j]);
      ++checked;
    }
  }
  CHECK(checked == 16);
}
