#include "core/reduction/splitter_candidates.h"

#include <algorithm>
#include <numbers>

#include "core/reduction/bone_frames.h"
#include "core/reduction/splitter_assignment.h"
#include "core/rig/transform.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {

constexpr double kSixtyDegrees = 60.0 * std::numbers::pi / 180.0;

// root -> 1 (along +x) -> fork 2 -> five arms along the 5-way's outlets, turned by `twist` about x.
Rig five_way_fork_rig(double twist) {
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

// root -> 1 -> 2 (along r * x) -> five arms along r * the 5-way's outlets: a fork turned by a general
// rotation, not a twist about the first bone.
static Rig turned_five_way_fork_rig(const Eigen::Quaterniond& r, bool arms_at_root) {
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

// The fork of five_way_fork_rig with the bone before it and the five arms driven (the fork bone is not).
std::vector<BranchingNode> fork_nodes(const Rig& rig) {
  const Skeleton& sk = rig.skeleton;
  std::vector<uint8_t> driven(sk.joint_count(), 0);
  driven[1] = 1;
  for (int arm = 0; arm < 5; ++arm) driven[3 + 2 * arm] = 1;
  std::vector<BranchingNode> nodes = find_branching_nodes(sk, bone_frames(sk), driven, 0);
  REQUIRE(nodes.size() == 1);
  return nodes;
}

}  // namespace

TEST_CASE("splitter_candidates: no branching, no candidates", "[splitter_candidates]") {
  const Rig chain = test::make_chain_rig(5, 1, 1);
  const Skeleton& sk = chain.skeleton;
  const std::vector<uint8_t> none(sk.joint_count(), 0);
  CHECK(find_branching_nodes(sk, bone_frames(sk), none, 0).empty());
  const std::vector<uint8_t> all(sk.joint_count(), 1);
  CHECK(find_branching_nodes(sk, bone_frames(sk), all, 0).empty());  // a chain never branches
  CHECK(splitter_candidates({}, test::kit_with_splitters(8, 1, 1, 1), kSixtyDegrees).empty());
}

TEST_CASE("splitter_candidates: a kit without splitters gives one phantom per branch",
          "[splitter_candidates]") {
  const Rig rig = five_way_fork_rig(0.0);
  const std::vector<BranchingNode> nodes = fork_nodes(rig);
  const std::vector<SplitterCandidate> cands =
      splitter_candidates(nodes, test::kit_with_splitters(8, 0, 0, 0), kSixtyDegrees);
  std::vector<int> covered_branches;
  for (const SplitterCandidate& c : cands) {
    CHECK(c.type == -1);
    CHECK(c.node == 0);
    REQUIRE(c.covered() == 1);
    for (size_t b = 0; b < c.outlet_of_branch.size(); ++b)
      if (c.outlet_of_branch[b] >= 0) covered_branches.push_back(static_cast<int>(b));
  }
  CHECK(covered_branches == std::vector<int>({0, 1, 2, 3, 4}));
}

TEST_CASE("splitter_candidates: the angle limit drops outlets that cannot reach their branches",
          "[splitter_candidates]") {
  // Fed through the undriven fork bone, a Y may only twist about x: its outlets stay 60 degrees off +x while
  // the arms along +-y and +-z are 90 degrees off, so no Y comes closer than 30 degrees to two arms, and only
  // opposite arms (outlets 180 degrees apart about x, like the Y's) get that close.
  const Rig rig = five_way_fork_rig(0.0);
  const std::vector<BranchingNode> nodes = fork_nodes(rig);
  REQUIRE_FALSE(nodes[0].free_orientation);
  const Kit y_only = test::kit_with_splitters(8, 0, 1, 0);
  auto two_branch_y = [&](double limit) {
    std::vector<SplitterCandidate> out;
    for (const SplitterCandidate& c : splitter_candidates(nodes, y_only, limit))
      if (c.type == 1 && c.covered() == 2) out.push_back(c);
    return out;
  };
  const auto wide = two_branch_y(kSixtyDegrees);
  REQUIRE_FALSE(wide.empty());
  double closest = 10.0;
  for (const SplitterCandidate& c : wide) {
    CHECK(c.max_angle <= kSixtyDegrees + 1e-12);
    CHECK(c.mean_angle <= c.max_angle + 1e-12);
    closest = std::min(closest, c.max_angle);
  }
  CHECK(closest == Approx(30.0 * std::numbers::pi / 180.0).margin(1e-9));
  // Branches 1, 2 are the arms along +y, -y; 3, 4 along +z, -z.
  const auto tight = two_branch_y(40.0 * std::numbers::pi / 180.0);
  REQUIRE(tight.size() == 2);
  for (const SplitterCandidate& c : tight) {
    const bool y_pair = c.outlet_of_branch[1] >= 0 && c.outlet_of_branch[2] >= 0;
    const bool z_pair = c.outlet_of_branch[3] >= 0 && c.outlet_of_branch[4] >= 0;
    CHECK((y_pair || z_pair));
  }
  CHECK(two_branch_y(10.0 * std::numbers::pi / 180.0).empty());
}

TEST_CASE("splitter_candidates: a 5-way fork gets the right outlet assignment", "[splitter_candidates]") {
  for (double twist_deg : {0.0, 30.0, -50.0}) {
    INFO("twist " << twist_deg);
    const Rig rig = five_way_fork_rig(twist_deg * std::numbers::pi / 180.0);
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
    const Kit kit = test::kit_with_splitters(8, 1, 1, 1);
    std::vector<SplitterCandidate> cands = splitter_candidates(nodes, kit, kSixtyDegrees);
    for (SplitterCandidate& c : cands) c.gain = c.covered();
    Result<SplitterAssignment> a = assign_splitters(sk, nodes, cands, kit, driven);
    REQUIRE(a);
    REQUIRE(a->chosen[0] >= 0);
    const SplitterCandidate& c = cands[a->chosen[0]];
    CHECK(c.type == 0);
    CHECK(c.outlet_of_branch == std::vector<int>({0, 1, 2, 3, 4}));
    CHECK(c.max_angle < 1e-9);
    CHECK(std::abs(Eigen::AngleAxisd(c.orientation).angle() -
                   std::abs(twist_deg) * std::numbers::pi / 180.0) < 1e-9);
    CHECK(a->pruned.empty());
    // Every candidate respects the 60-degree filter.
    for (const SplitterCandidate& k : cands) CHECK(k.max_angle <= kSixtyDegrees + 1e-12);
  }
}

TEST_CASE("splitter_candidates: a splitter fed by the joint at its node or by the base turns freely",
          "[splitter_candidates]") {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, 1.0, -0.5).normalized()));
  const Kit kit = test::kit_with_splitters(8, 1, 0, 0);
  {
    // The joint at the fork (2) is driven: its incoming segment 1 -> 2 is r * x, the arms r * outlets.
    const Rig rig = turned_five_way_fork_rig(r, false);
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
    for (const SplitterCandidate& c : splitter_candidates(nodes, kit, kSixtyDegrees))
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
    for (const SplitterCandidate& c : splitter_candidates(fixed, kit, kSixtyDegrees))
      if (c.type >= 0)
        CHECK(Eigen::AngleAxisd(c.orientation).axis().cross(Eigen::Vector3d::UnitX()).norm() < 1e-9);
  }
  {
    // Arms at the root, nothing driven above: the base feeds the splitter, any orientation goes.
    const Rig rig = turned_five_way_fork_rig(r, true);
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
    for (const SplitterCandidate& c : splitter_candidates(nodes, kit, kSixtyDegrees))
      if (c.covered() == 4) best = std::min(best, c.max_angle);
    CHECK(best < 1e-9);
  }
}
