// validate_plan: every rule, one mutation of a valid plan each, then the valid plans of the fixtures.
#include "core/device/plan.h"

#include "plan_fixtures.h"
#include "test_support.h"

using namespace tangible;

namespace {

std::string plan_rule_error(const Plan& plan) {
  const Status s = validate_plan(plan);
  return s ? std::string() : s.error();
}

}  // namespace

TEST_CASE("validate_plan rejects each broken rule and names the field", "[plan]") {
  CHECK(plan_rule_error(Plan{}) == "parts: the plan has no parts");

  Plan plan = test::branching_test_plan();
  plan.parts[4].parent = 7;  // J3 after its parent
  CHECK(plan_rule_error(plan) == "parts[4].parent: 7 is not an earlier part");

  plan = test::branching_test_plan();
  plan.parts[1].parent = -1;  // two bases
  CHECK(plan_rule_error(plan) ==
        "parts[1].parent: -1 makes parts[1] (S1) a second base part (only parts[0] is the base)");

  plan = test::branching_test_plan();
  plan.parts[2].parent_outlet = 5;  // the 5-way has outlets 0..4
  CHECK(plan_rule_error(plan) == "parts[2].parent_outlet: 5 is not an outlet of part 1 (it has 5)");
  plan.parts[2].parent_outlet = -1;
  CHECK(plan_rule_error(plan) == "parts[2].parent_outlet: -1 is not an outlet of part 1 (it has 5)");

  plan = test::branching_test_plan();
  plan.parts[1].parent_outlet = 1;  // a joint has one outlet
  CHECK(plan_rule_error(plan) == "parts[1].parent_outlet: 1 is not an outlet of part 0 (it has 1)");

  plan = test::branching_test_plan();
  plan.parts[6].splitter_type = 3;  // the kit has three types
  CHECK(plan_rule_error(plan) ==
        "parts[6].splitter_index: 3 is not a splitter type of kit 'test-default' (it has 3)");
  plan.parts[6].splitter_type = -1;  // only a phantom may have none
  CHECK(plan_rule_error(plan) ==
        "parts[6].splitter_index: -1 is not a splitter type of kit 'test-default' (it has 3)");

  plan = test::branching_test_plan();
  plan.parts[2].phantom = true;
  CHECK(plan_rule_error(plan) == "parts[2].phantom: a joint cannot be a phantom");

  plan = test::branching_test_plan();
  plan.parts[8].parent_outlet = 1;  // J5 and J6 on the same outlet of S2
  CHECK(plan_rule_error(plan) ==
        "parts[8].parent_outlet: parts[8] (J6) and parts[7] (J5) both plug into outlet 2 of parts[6] (S2)");

  plan = test::branching_test_plan();
  plan.parts[4].parent_outlet = 0;
  plan.parts[4].parent = 3;  // J3 below the phantom P1, which sits on J2's only outlet: fine
  CHECK(plan_rule_error(plan).empty());
  PlanPart second = plan.parts[4];
  second.label = "J7";
  second.joint = 9;
  plan.parts.push_back(second);  // a second part below the phantom: it shares J2's outlet with J3
  CHECK(plan_rule_error(plan) ==
        "parts[9].parent_outlet: parts[9] (J7) and parts[4] (J3) both plug into outlet 1 of parts[2] (J2)");

  plan = test::branching_test_plan();
  plan.parts[5].joint = -1;  // a joint part drives a joint
  CHECK(plan_rule_error(plan) == "parts[5].joint: -1 is not a skeleton joint");
  plan = test::branching_test_plan();
  plan.joint_nodes = {0, 1, 2, 3, 4, 5, 6, 7};  // a known skeleton of 8 joints; J6 names joint 8
  CHECK(plan_rule_error(plan) == "parts[8].joint: 8 is not a skeleton joint (the skeleton has 8)");

  plan = test::branching_test_plan();
  plan.joint_nodes.assign(9, 0);
  plan.samples.resize(1);
  plan.samples[0].device_rotations.resize(3);
  plan.samples[0].local_rotations.resize(9);
  CHECK(plan_rule_error(plan) == "samples[0].device_rotations: 3 rotations for 9 parts");
  plan.samples[0].device_rotations.resize(9);
  plan.samples[0].local_rotations.resize(8);
  CHECK(plan_rule_error(plan) == "samples[0].rotations: 8 rotations for 9 joints");
  plan.samples[0].local_rotations.resize(9);
  CHECK(plan_rule_error(plan).empty());
  plan.attachments = {{3, 9}};
  CHECK(plan_rule_error(plan) == "attachments[0].anchor: 9 is not a skeleton joint");

  Plan only_phantom;
  only_phantom.kit = test::default_test_kit();
  only_phantom.parts = {test::joint_part("P", -1, 0, 0)};
  only_phantom.parts[0].kind = PartKind::kSplitter;
  only_phantom.parts[0].phantom = true;
  CHECK(plan_rule_error(only_phantom) == "parts: every part is a phantom: there is no physical part");
}

TEST_CASE("validate_plan accepts the fixture plans", "[plan]") {
  CHECK(plan_rule_error(test::branching_test_plan()).empty());
  CHECK(plan_rule_error(test::ten_part_plan()).empty());
  Plan plan = test::ten_part_plan();
  plan.joint_nodes.assign(plan.parts.size(), 0);
  CHECK(plan_rule_error(plan).empty());
}
