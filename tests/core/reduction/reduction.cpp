#include "core/reduction/reduction.h"

#include <cmath>
#include <numbers>

#include "core/device/joint_limits.h"
#include "core/reduction/node_weights.h"
#include "core/rig/transform.h"
#include "reduction_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {

void check_plan(const Rig& rig, const Kit& kit, const Plan& plan) {
  const Skeleton& sk = rig.skeleton;
  CHECK(plan.joint_part_count() <= kit.joints);
  std::vector<int> used(kit.splitters.size(), 0);
  std::vector<std::vector<int>> outlet_users(plan.parts.size());
  int bases = 0;
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PlanPart& p = plan.parts[i];
    CHECK(p.parent < static_cast<int>(i));
    bases += p.parent < 0;
    if (p.kind == PartKind::kSplitter) {
      REQUIRE(p.splitter_type >= 0);
      ++used[p.splitter_type];
    } else {
      // The bind pose is reproduced at the rest rotation.
      CHECK(quat_angle(p.pre * p.rest_rotation * p.post, sk.bind_local[p.joint].rotation) < 1e-9);
    }
    if (p.parent >= 0) {
      for (int o : outlet_users[p.parent]) CHECK(o != p.parent_outlet);  // one part per outlet
      outlet_users[p.parent].push_back(p.parent_outlet);
    }
  }
  if (!plan.parts.empty()) CHECK(bases == 1);
  for (size_t t = 0; t < used.size(); ++t) CHECK(used[t] <= kit.splitters[t].count);
  const ErrorModel m = make_error_model(sk, node_weights(sk, rig.mesh));
  double total = 0.0;
  for (const PlanSample& s : plan.samples) {
    REQUIRE(s.local_rotations.size() == static_cast<size_t>(sk.joint_count()));
    REQUIRE(s.device_rotations.size() == plan.parts.size());
    for (size_t i = 0; i < plan.parts.size(); ++i) {
      const PlanPart& p = plan.parts[i];
      if (p.kind == PartKind::kJoint)  // the retargeting contract
        CHECK(quat_angle(p.pre * s.device_rotations[i] * p.post, s.local_rotations[p.joint]) < 1e-9);
    }
    for (int j = 0; j < sk.joint_count(); ++j)
      if (plan.part_driving(j) < 0)
        CHECK(quat_angle(s.local_rotations[j], sk.bind_local[j].rotation) < 1e-12);
    // The reported errors come back from the rotations alone.
    Matrix4dVector dev, ref;
    const Pose& pose = rig.samples[static_cast<size_t>(&s - plan.samples.data())].pose;
    device_pose_world(sk, m, pose, s.local_rotations, true, dev);
    device_pose_world(sk, m, pose, local_rotations_of(pose), true, ref);
    CHECK(pose_objective(m, dev, ref) == Approx(s.error).epsilon(1e-9).margin(1e-15));
    device_pose_world(sk, m, pose, s.local_rotations, false, dev);
    device_pose_world(sk, m, pose, local_rotations_of(pose), false, ref);
    CHECK(position_error(m, dev, ref) == Approx(s.position_error).epsilon(1e-9).margin(1e-15));
    total += s.error;
  }
  CHECK(plan.error_total == Approx(total));
  // All-rigid (every bone at bind) is a device pose only if every joint reaches its rest rotation.
  bool rest_reachable = true;
  for (const PlanPart& p : plan.parts)
    if (p.kind == PartKind::kJoint)
      rest_reachable &= reachable_joint_rotation(p.rest_rotation, kit.joint).angularDistance(p.rest_rotation) < 1e-9;
  if (rest_reachable) CHECK(plan.error_total <= plan.error_rigid);
}

}  // namespace

TEST_CASE("reduce: invalid inputs are errors", "[reduction]") {
  Rig empty;
  empty.source_path = "x.glb";
  CHECK(reduce(empty, test::kit_with_splitters(8, 1, 1, 1), {}).error() ==
        "x.glb: the rig has no joints: nothing to reduce");
  Rig no_samples = test::make_chain_rig(4, 0, 1);
  CHECK(reduce(no_samples, test::kit_with_splitters(8, 1, 1, 1), {}).error().find("no sample poses") !=
        std::string::npos);
  Rig rig = test::make_chain_rig(4, 2, 1);
  CHECK(reduce(rig, test::kit_with_splitters(-1, 1, 1, 1), {}).error() == "kit test: joints must be >= 0");
  CHECK(reduce(rig, test::kit_with_splitters(3, -1, 1, 1), {}).error() ==
        "kit test: splitter 5-way: count must be >= 0");
  std::atomic<bool> cancel{true};
  ReductionOptions o;
  o.cancel = &cancel;
  CHECK(reduce(rig, test::kit_with_splitters(3, 1, 1, 1), o).error() == "reduction cancelled");
}

// A DIY-like joint (no twist2) with tight end stops, so that random sample poses run into them.
JointType tight_joint() {
  const double d = std::numbers::pi / 180.0;
  JointType t;
  t.has_angle = {true, true, true, false};
  t.min_angle = {-20 * d, -15 * d, -15 * d, -JointType::kEndless};
  t.max_angle = {20 * d, 15 * d, 15 * d, JointType::kEndless};
  return t;
}

TEST_CASE("reduce: a kit joint with invalid end stops is an error", "[reduction][limits]") {
  const Rig rig = test::make_chain_rig(4, 2, 1);
  Kit kit = test::kit_with_splitters(3, 0, 0, 0);
  kit.joint = tight_joint();
  kit.joint.min_angle[1] = 5 * std::numbers::pi / 180.0;  // 0 out of reach
  CHECK(reduce(rig, kit, {}).error() ==
        "kit test: joint: bend_a: end stops [5, 15] degrees: expected min <= 0 <= max");
  kit.joint = tight_joint();
  kit.joint.max_angle[0] = std::nan("");
  CHECK(reduce(rig, kit, {}).error().find("kit test: joint: twist1: end stops") == 0);
  kit.joint.has_angle.fill(false);
  CHECK(reduce(rig, kit, {}).error() == "kit test: joint: has no angle (twist1, bend_a, bend_b, twist2)");
}

TEST_CASE("reduce: with the kit joint's end stops every fitted angle is within them", "[reduction][limits]") {
  const Rig rig = test::make_branching_rig(8, 4);
  const Kit free_kit = test::kit_with_splitters(8, 1, 1, 1);
  Kit kit = free_kit;
  kit.joint = tight_joint();
  Result<Plan> plan = reduce(rig, kit, {});
  Result<Plan> free_plan = reduce(rig, free_kit, {});
  REQUIRE(plan);
  REQUIRE(free_plan);
  check_plan(rig, kit, *plan);
  const double eps = 1e-9;
  int at_stop = 0, free_out_of_reach = 0;
  for (const PlanSample& s : plan->samples)
    for (size_t i = 0; i < plan->parts.size(); ++i) {
      if (plan->parts[i].kind != PartKind::kJoint) continue;
      // The device rotation is one the joint takes: its own angles, within the stops, give it back.
      const JointAngles a = reachable_joint_angles(s.device_rotations[i], kit.joint);
      CHECK(joint_rotation(a).angularDistance(s.device_rotations[i]) < 1e-9);
      const double v[4] = {a.twist1, a.bend_a, a.bend_b, a.twist2};
      CHECK(a.twist2 == 0.0);  // the joint has no second twist ring
      for (int k = 0; k < 3; ++k) {
        CHECK(v[k] >= kit.joint.min_angle[k] - eps);
        CHECK(v[k] <= kit.joint.max_angle[k] + eps);
        at_stop += std::abs(v[k] - kit.joint.min_angle[k]) < 1e-6 || std::abs(v[k] - kit.joint.max_angle[k]) < 1e-6;
      }
    }
  for (const PlanSample& s : free_plan->samples)
    for (size_t i = 0; i < free_plan->parts.size(); ++i)
      if (free_plan->parts[i].kind == PartKind::kJoint)
        free_out_of_reach +=
            reachable_joint_rotation(s.device_rotations[i], kit.joint).angularDistance(s.device_rotations[i]) > 1e-6;
  INFO("angles at a stop " << at_stop << ", free rotations out of reach " << free_out_of_reach);
  REQUIRE(free_out_of_reach > 0);  // the stops matter for this rig
  CHECK(at_stop > 0);
  CHECK(plan->error_total >= free_plan->error_total * (1.0 - 1e-9));
  // The same device (the search ranks candidates without the stops): clamping the free fit afterwards is
  // a feasible answer, and the fit within the stops does at least as well on every sample.
  REQUIRE(plan->parts.size() == free_plan->parts.size());
  const Skeleton& sk = rig.skeleton;
  const ErrorModel m = make_error_model(sk, node_weights(sk, rig.mesh));
  for (size_t si = 0; si < plan->samples.size(); ++si) {
    std::vector<Eigen::Quaterniond> clamped = free_plan->samples[si].local_rotations;
    for (const PlanPart& p : free_plan->parts)
      if (p.kind == PartKind::kJoint)
        clamped[p.joint] = p.pre *
                           reachable_joint_rotation(
                               (p.pre.conjugate() * clamped[p.joint] * p.post.conjugate()).normalized(), kit.joint) *
                           p.post;
    Matrix4dVector dev, ref;
    const Pose& pose = rig.samples[si].pose;
    device_pose_world(sk, m, pose, clamped, true, dev);
    device_pose_world(sk, m, pose, local_rotations_of(pose), true, ref);
    CHECK(plan->samples[si].error <= pose_objective(m, dev, ref) * (1.0 + 1e-9) + 1e-15);
  }
}

TEST_CASE("reduce: a chain needs no splitter and uses the joints it can", "[reduction]") {
  const Rig rig = test::make_chain_rig(6, 5, 2);
  for (int joints : {0, 2, 4, 8}) {
    Result<Plan> plan = reduce(rig, test::kit_with_splitters(joints, 1, 1, 1), {});
    REQUIRE(plan);
    CHECK(plan->joint_part_count() == std::min(joints, 5));
    for (const PlanPart& p : plan->parts) CHECK(p.kind == PartKind::kJoint);
    check_plan(rig, test::kit_with_splitters(joints, 1, 1, 1), *plan);
  }
}

TEST_CASE("reduce: never exceeds the kit and builds a consistent device", "[reduction]") {
  const Rig rig = test::make_branching_rig(6, 4);
  for (const Kit& kit : {test::kit_with_splitters(3, 0, 0, 0), test::kit_with_splitters(6, 0, 1, 0),
                         test::kit_with_splitters(8, 1, 1, 1), test::kit_with_splitters(10, 0, 0, 1),
                         test::kit_with_splitters(10, 2, 2, 2)}) {
    Result<Plan> plan = reduce(rig, kit, {});
    REQUIRE(plan);
    check_plan(rig, kit, *plan);
  }
  // No splitters at all: the device is one chain.
  Result<Plan> chain = reduce(rig, test::kit_with_splitters(10, 0, 0, 0), {});
  REQUIRE(chain);
  std::vector<int> children(chain->parts.size(), 0);
  for (const PlanPart& p : chain->parts)
    if (p.parent >= 0) ++children[p.parent];
  for (int c : children) CHECK(c <= 1);
}

TEST_CASE("reduce: the same plan with 1 and 2 threads", "[reduction][threads]") {
  const Rig rig = test::make_branching_rig(8, 9);
  ReductionOptions one, two;
  one.threads = 1;
  two.threads = 2;
  Result<Plan> a = reduce(rig, test::kit_with_splitters(8, 1, 1, 1), one);
  Result<Plan> b = reduce(rig, test::kit_with_splitters(8, 1, 1, 1), two);
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(a->parts.size() == b->parts.size());
  for (size_t i = 0; i < a->parts.size(); ++i) {
    CHECK(a->parts[i].joint == b->parts[i].joint);
    CHECK(a->parts[i].parent == b->parts[i].parent);
    CHECK(a->parts[i].parent_outlet == b->parts[i].parent_outlet);
    CHECK(a->parts[i].splitter_type == b->parts[i].splitter_type);
  }
  CHECK(a->error_total == b->error_total);  // bit for bit
  CHECK(a->local_search_gain == b->local_search_gain);
}

TEST_CASE("reduce: a bigger kit never does worse", "[reduction]") {
  // The paper's 18-joint kit holds the default kit (8 joints, one splitter of each type) and more.
  for (unsigned seed : {4u, 6u, 9u}) {
    INFO("seed " << seed);
    const Rig rig = test::make_branching_rig(6, seed);
    Result<Plan> small = reduce(rig, test::kit_with_splitters(8, 1, 1, 1), {});
    Result<Plan> big = reduce(rig, test::kit_with_splitters(18, 3, 2, 2), {});
    REQUIRE(small);
    REQUIRE(big);
    check_plan(rig, test::kit_with_splitters(18, 3, 2, 2), *big);
    CHECK(big->error_total <= small->error_total * (1.0 + 1e-6));
    CHECK(big->joint_part_count() >= small->joint_part_count());
  }
}

TEST_CASE("reduce: a joint at a branching node carries the splitter it feeds straight on", "[reduction]") {
  const Rig rig = test::make_branching_rig(6, 4);
  int seen = 0;
  for (const Kit& kit : {test::kit_with_splitters(8, 1, 1, 1), test::kit_with_splitters(10, 2, 2, 2)}) {
    Result<Plan> plan = reduce(rig, kit, {});
    REQUIRE(plan);
    for (const PlanPart& p : plan->parts) {
      if (p.kind != PartKind::kSplitter || p.parent < 0) continue;
      const PlanPart& feeder = plan->parts[p.parent];
      // Plugged into the joint at its own node: the joint's part frame is the splitter's (no turn).
      if (feeder.kind != PartKind::kJoint || feeder.joint != p.joint) continue;
      ++seen;
      CHECK(quat_angle(p.orientation, Eigen::Quaterniond::Identity()) < 1e-9);
    }
  }
  CHECK(seen > 0);
}

TEST_CASE("error_curve: error never increases with more joints", "[reduction]") {
  const Rig rig = test::make_branching_rig(5, 6);
  Result<std::vector<CurvePoint>> c = error_curve(rig, test::kit_with_splitters(0, 1, 1, 1), 8, {});
  REQUIRE(c);
  REQUIRE(c->size() == 9);
  CHECK((*c)[0].ratio == Approx(1.0));
  for (size_t k = 1; k < c->size(); ++k) {
    CHECK((*c)[k].greedy_ratio <= (*c)[k - 1].greedy_ratio * (1 + 1e-9));
    CHECK((*c)[k].ratio <= 1.0 + 1e-12);
  }
}

TEST_CASE("select_samples: all or a deterministic farthest-point subset", "[reduction]") {
  const Rig rig = test::make_chain_rig(4, 20, 3);
  CHECK(select_samples(rig, 0).size() == 20);
  CHECK(select_samples(rig, 50).size() == 20);
  const std::vector<int> s = select_samples(rig, 5);
  CHECK(s.size() == 5);
  CHECK(s == select_samples(rig, 5));
  CHECK(s.front() == 0);
}
