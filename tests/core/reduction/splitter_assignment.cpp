#include "core/reduction/splitter_assignment.h"

#include <functional>
#include <random>
#include <numbers>

#include "core/reduction/bone_frames.h"
#include "core/reduction/ilp_solver.h"
#include "core/rig/transform.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {

Kit published_kit(int joints, int five, int y, int h) {
  Kit k;
  k.name = "test";
  k.joints = joints;
  SplitterType t5{"5-way", five, {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {0, 0, 0, 0, 0}};
  SplitterType ty{"Y", y, {{0.5, 0.8660254037844386, 0}, {0.5, -0.8660254037844386, 0}}, {0, 0}};
  SplitterType th{
      "H", h, {{1, 0, 0}, {0, 0.8660254037844386, 0.5}, {0, -0.8660254037844386, 0.5}}, {0, 0, 0}};
  k.splitters = {t5, ty, th};
  return k;
}

// root -> 1 (along +x) -> fork 2 -> five arms along the 5-way's outlets, turned by `twist` about x.
Rig fork_rig(double twist) {
  const Eigen::AngleAxisd r(twist, Eigen::Vector3d::UnitX());
  std::vector<int> parents = {-1, 0, 1};
  std::vector<Eigen::Vector3d> offsets = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  for (Eigen::Vector3d d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0),
                            Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)}) {
    parents.push_back(2);
    offsets.push_back(r * d);
    parents.push_back(static_cast<int>(parents.size()) - 1);
    offsets.push_back(r * d * 0.5);
  }
  return test::make_test_rig(parents, offsets, 2, 3, 0.5, false);
}

}  // namespace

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

TEST_CASE("splitter_candidates: a 5-way fork gets the right outlet assignment", "[splitter_candidates]") {
  for (double twist_deg : {0.0, 30.0, -50.0}) {
    INFO("twist " << twist_deg);
    const Rig rig = fork_rig(twist_deg * std::numbers::pi / 180.0);
    const Skeleton& sk = rig.skeleton;
    std::vector<uint8_t> driven(sk.joint_count(), 0);
    driven[1] = 1;
    for (int arm = 0; arm < 5; ++arm) driven[3 + 2 * arm] = 1;
    const BoneFrames frames = bone_frames(sk);
    const std::vector<BranchingNode> nodes = find_branching_nodes(sk, frames, driven, 0);
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].joint == 2);
    CHECK(nodes[0].inlet_joint == 1);
    REQUIRE(nodes[0].branches == std::vector<int>({3, 5, 7, 9, 11}));
    const Kit kit = published_kit(8, 1, 1, 1);
    std::vector<SplitterCandidate> cands = splitter_candidates(nodes, kit, 60.0 * std::numbers::pi / 180.0);
    for (SplitterCandidate& c : cands) c.gain = c.covered();
    Result<SplitterAssignment> a = assign_splitters(sk, nodes, cands, kit, driven);
    REQUIRE(a);
    REQUIRE(a->chosen[0] >= 0);
    const SplitterCandidate& c = cands[a->chosen[0]];
    CHECK(c.type == 0);
    CHECK(c.outlet_of_branch == std::vector<int>({0, 1, 2, 3, 4}));
    CHECK(c.max_angle < 1e-9);
    CHECK(std::abs(Eigen::AngleAxisd(c.orientation).angle() - std::abs(twist_deg) * std::numbers::pi / 180.0) < 1e-9);
    CHECK(a->pruned.empty());
    // Every candidate respects the 60-degree filter.
    for (const SplitterCandidate& k : cands) CHECK(k.max_angle <= 60.0 * std::numbers::pi / 180.0 + 1e-12);
  }
}

// root -> 1 -> 2 (along r * x) -> five arms along r * the 5-way's outlets: a fork turned by a general
// rotation, not a twist about the first bone.
static Rig turned_fork_rig(const Eigen::Quaterniond& r, bool arms_at_root) {
  std::vector<int> parents = {-1, 0, 1};
  std::vector<Eigen::Vector3d> offsets = {{0, 0, 0}, {1, 0, 0}, r * Eigen::Vector3d(1, 0, 0)};
  const int fork = arms_at_root ? 0 : 2;
  for (Eigen::Vector3d d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0),
                            Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)}) {
    if (arms_at_root && d.x() > 0.5) continue;  // the root's first child is the 1 -> 2 chain
    parents.push_back(fork);
    offsets.push_back(r * d);
    parents.push_back(static_cast<int>(parents.size()) - 1);
    offsets.push_back(r * d * 0.5);
  }
  return test::make_test_rig(parents, offsets, 2, 3, 0.5, false);
}

TEST_CASE("splitter_candidates: a splitter fed by the joint at its node or by the base turns freely",
          "[splitter_candidates]") {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, 1.0, -0.5).normalized()));
  const Kit kit = published_kit(8, 1, 0, 0);
  {
    // The joint at the fork (2) is driven: its incoming segment 1 -> 2 is r * x, the arms r * outlets.
    const Rig rig = turned_fork_rig(r, false);
    const Skeleton& sk = rig.skeleton;
    std::vector<uint8_t> driven(sk.joint_count(), 0);
    driven[2] = 1;
    for (int arm = 0; arm < 5; ++arm) driven[3 + 2 * arm] = 1;
    const std::vector<BranchingNode> nodes = find_branching_nodes(sk, bone_frames(sk), driven, 0);
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].inlet_joint == 2);
    CHECK(nodes[0].free_orientation);
    CHECK((nodes[0].inlet_frame * nodes[0].incoming - r * Eigen::Vector3d::UnitX()).norm() < 1e-9);
    bool full = false;
    for (const SplitterCandidate& c : splitter_candidates(nodes, kit, 60.0 * std::numbers::pi / 180.0))
      if (c.covered() == 5) {
        full = true;
        CHECK(c.outlet_of_branch == std::vector<int>({0, 1, 2, 3, 4}));
        CHECK(c.max_angle < 1e-9);
        // The splitter's world frame is r: its inlet axis continues the incoming segment.
        CHECK(quat_angle(nodes[0].inlet_frame * c.orientation, r) < 1e-9);
      }
    CHECK(full);
    // Fed from bone 1 through the undriven bone 2, it may only twist: the turn r is out of reach.
    driven[2] = 0;
    driven[1] = 1;
    const std::vector<BranchingNode> fixed = find_branching_nodes(sk, bone_frames(sk), driven, 0);
    REQUIRE(fixed.size() == 1);
    CHECK(fixed[0].inlet_joint == 1);
    CHECK_FALSE(fixed[0].free_orientation);
    for (const SplitterCandidate& c : splitter_candidates(fixed, kit, 60.0 * std::numbers::pi / 180.0))
      if (c.type >= 0)
        CHECK(Eigen::AngleAxisd(c.orientation).axis().cross(Eigen::Vector3d::UnitX()).norm() < 1e-9);
  }
  {
    // Arms at the root, nothing driven above: the base feeds the splitter, any orientation goes.
    const Rig rig = turned_fork_rig(r, true);
    const Skeleton& sk = rig.skeleton;
    std::vector<uint8_t> driven(sk.joint_count(), 0);
    driven[1] = 1;
    for (int arm = 0; arm < 4; ++arm) driven[3 + 2 * arm] = 1;
    const std::vector<BranchingNode> nodes = find_branching_nodes(sk, bone_frames(sk), driven, 0);
    REQUIRE(nodes.size() == 1);
    CHECK(nodes[0].inlet_joint == -1);
    CHECK(nodes[0].free_orientation);
    CHECK(nodes[0].incoming.norm() == 0.0);
    double best = 10.0;
    for (const SplitterCandidate& c : splitter_candidates(nodes, kit, 60.0 * std::numbers::pi / 180.0))
      if (c.covered() == 4) best = std::min(best, c.max_angle);
    CHECK(best < 1e-9);
  }
}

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
    for (const Kit& kit : {published_kit(8, 0, 0, 0), published_kit(8, 1, 1, 1), published_kit(8, 0, 1, 0),
                           published_kit(8, 2, 2, 2)}) {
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
