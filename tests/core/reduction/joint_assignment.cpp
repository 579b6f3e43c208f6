#include "core/reduction/joint_assignment.h"

#include <functional>

#include "core/reduction/local_search.h"
#include "core/reduction/node_weights.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {

struct Setup {
  Rig rig;
  ErrorModel model;
  DeviceObjective objective;
  std::vector<uint8_t> candidates;
  explicit Setup(Rig r, ThreadPool* pool = nullptr) : rig(std::move(r)) {
    model = make_error_model(rig.skeleton, node_weights(rig.skeleton, rig.mesh));
    objective.skeleton = &rig.skeleton;
    objective.model = &model;
    objective.pool = pool;
    for (const SamplePose& sp : rig.samples) objective.samples.push_back(make_sample_targets(rig.skeleton, model, sp.pose, true));
    candidates.assign(rig.skeleton.joint_count(), 1);
    candidates[0] = 0;  // the root is placed by the sample
  }
};

// Best total over all sets of exactly k candidates.
double exhaustive(const Setup& s, int k) {
  const int n = s.rig.skeleton.joint_count();
  double best = 1e300;
  std::vector<uint8_t> set(n, 0);
  std::function<void(int, int)> rec = [&](int from, int left) {
    if (left == 0) {
      best = std::min(best, s.objective.total(set));
      return;
    }
    for (int j = from; j < n; ++j) {
      if (!s.candidates[j]) continue;
      set[j] = 1;
      rec(j + 1, left - 1);
      set[j] = 0;
    }
  };
  rec(0, k);
  return best;
}

}  // namespace

TEST_CASE("joint_assignment: no candidates or no joints leaves the set unchanged", "[joint_assignment]") {
  Setup s(test::make_chain_rig(5, 3, 1));
  const std::vector<uint8_t> none(5, 0);
  JointAssignment a = assign_joints_greedy(s.objective, none, none, 3);
  CHECK(a.added.empty());
  CHECK(a.driven == none);
  a = assign_joints_greedy(s.objective, none, s.candidates, 0);
  CHECK(a.added.empty());
}

TEST_CASE("joint_assignment: error never increases with more joints", "[joint_assignment]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    Setup s(test::make_branching_rig(5, seed));
    JointAssignment a = assign_joints_greedy(s.objective, std::vector<uint8_t>(11, 0), s.candidates, 10);
    REQUIRE(a.added.size() == 10);
    CHECK(a.error_after[0] <= a.error_start);
    for (size_t k = 1; k < a.error_after.size(); ++k) CHECK(a.error_after[k] <= a.error_after[k - 1] * (1 + 1e-9));
    CHECK(a.error_after.back() < 1e-6 * a.error_start);  // every bone driven: the samples are reached
  }
}

TEST_CASE("joint_assignment: greedy (+ local search on branching rigs) equals exhaustive search for k <= 3",
          "[joint_assignment]") {
  // Greedy alone is exhaustive-optimal for k = 1 and on chains; on branching rigs it is not always
  // (measured gap up to ~15% at k = 2, 3), and the local search that follows it closes the gap.
  int cases = 0, greedy_optimal = 0;
  for (unsigned seed : {4u, 5u, 6u}) {
    for (int shape = 0; shape < 2; ++shape) {
      Setup s(shape == 0 ? test::make_chain_rig(6, 4, seed) : test::make_branching_rig(4, seed));
      const int n = s.rig.skeleton.joint_count();
      JointAssignment a = assign_joints_greedy(s.objective, std::vector<uint8_t>(n, 0), s.candidates, 3);
      for (int k = 1; k <= 3; ++k) {
        INFO("seed " << seed << " shape " << (shape == 0 ? "chain" : "branching") << " k " << k);
        const double best = exhaustive(s, k);
        const double greedy = a.error_after[k - 1];
        CHECK(greedy >= best * (1 - 1e-3));
        if (shape == 0 || k == 1) CHECK(greedy == Approx(best).epsilon(1e-3));
        greedy_optimal += greedy <= best * (1 + 1e-3);
        JointAssignment ak = assign_joints_greedy(s.objective, std::vector<uint8_t>(n, 0), s.candidates, k);
        LocalSearchResult ls = local_search(s.objective, ak.driven, s.candidates, 0);
        CHECK(ls.error_after == Approx(best).epsilon(1e-3));
        ++cases;
      }
    }
  }
  CHECK(cases == 18);
  WARN("greedy alone optimal in " << greedy_optimal << " of " << cases << " cases");
}

TEST_CASE("local_search: never makes things worse and keeps the joint count", "[local_search]") {
  for (unsigned seed : {7u, 8u, 9u}) {
    Setup s(test::make_branching_rig(5, seed));
    // A deliberately poor start: joints at the leaves.
    std::vector<uint8_t> start(11, 0);
    start[3] = start[7] = start[10] = 1;
    LocalSearchResult r = local_search(s.objective, start, s.candidates, 0);
    CHECK(r.error_after <= r.error_before);
    int count = 0;
    for (uint8_t d : r.driven) count += d;
    CHECK(count == 3);
    CHECK(r.error_after == Approx(s.objective.total(r.driven)));
    CHECK(r.moves > 0);
    // From a greedy result it can only help.
    JointAssignment a = assign_joints_greedy(s.objective, std::vector<uint8_t>(11, 0), s.candidates, 3);
    LocalSearchResult g = local_search(s.objective, a.driven, s.candidates, 2);
    CHECK(g.error_after <= a.error_after.back() * (1 + 1e-12));
  }
}

TEST_CASE("joint_assignment: the same result with 1 and 2 threads", "[joint_assignment][threads]") {
  ThreadPool one(1), two(2);
  Setup a(test::make_branching_rig(6, 12), &one), b(test::make_branching_rig(6, 12), &two);
  JointAssignment ra = assign_joints_greedy(a.objective, std::vector<uint8_t>(11, 0), a.candidates, 5);
  JointAssignment rb = assign_joints_greedy(b.objective, std::vector<uint8_t>(11, 0), b.candidates, 5);
  CHECK(ra.added == rb.added);
  CHECK(ra.error_after == rb.error_after);  // bit for bit
}

TEST_CASE("tree_distance: edges between joints", "[local_search]") {
  const Rig rig = test::make_branching_rig(1, 1);
  CHECK(tree_distance(rig.skeleton, 3, 3) == 0);
  CHECK(tree_distance(rig.skeleton, 3, 2) == 1);
  CHECK(tree_distance(rig.skeleton, 5, 7) == 4);
  CHECK(tree_distance(rig.skeleton, 9, 10) == 2);
}
