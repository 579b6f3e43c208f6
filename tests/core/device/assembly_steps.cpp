#include "core/device/assembly_steps.h"

#include <cmath>
#include <numbers>

#include "plan_fixtures.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("assembly_steps rejects a skeleton without the plan's joints", "[assembly_steps]") {
  // The plan's rules are validate_plan's (tests/core/device/plan.cpp); this is the plan against a rig.
  const Plan plan = test::branching_test_plan();
  Skeleton small;
  small.parents = {-1, 0};
  small.names = {"a", "b"};
  auto r = assembly_steps(plan, &small);  // parts name joints up to 8
  REQUIRE_FALSE(r.ok());
  CHECK(r.error() == "plan: parts[2].joint (J2): joint 2 is not in the rig (2 joints)");
}

TEST_CASE("assembly_steps: one step per physical part, base outward, phantoms skipped", "[assembly_steps]") {
  const Plan plan = test::branching_test_plan();
  auto r = assembly_steps(plan);
  REQUIRE(r.ok());
  const AssemblyInstructions& ins = *r;
  CHECK(ins.phantom_count == 1);
  REQUIRE(ins.steps.size() == 8);
  // Depth first, outlets in number order: S1's outlet 1 (J4 branch) before outlet 2 (J2 branch).
  std::vector<std::string> order;
  for (const AssemblyStep& s : ins.steps) order.push_back(s.label);
  CHECK(order == std::vector<std::string>{"J1", "S1", "J4", "S2", "J6", "J5", "J2", "J3"});

  CHECK(ins.steps[0].parent_part == -1);
  CHECK(ins.steps[0].text == "Start with joint J1: it is the base of the device.");
  CHECK(ins.steps[1].text == "Plug 5-way splitter S1 into the outlet of joint J1.");
  CHECK(ins.steps[2].text == "Plug joint J4 into outlet 1 of 5-way splitter S1.");
  CHECK(ins.steps[5].text == "Plug joint J5 into outlet 2 of Y splitter S2.");
  // J3 sits below phantom P1, which sits on J2: J3 plugs straight into J2.
  CHECK(ins.steps[7].parent_label == "J2");
  CHECK(ins.steps[7].parent_part == 2);
  CHECK(ins.steps[7].text == "Plug joint J3 into the outlet of joint J2.");
  for (const AssemblyStep& s : ins.steps) {
    CHECK_FALSE(plan.parts[s.part].phantom);
    if (s.parent_part >= 0) CHECK_FALSE(plan.parts[s.parent_part].phantom);
  }

  REQUIRE(ins.bill.size() == 4);
  CHECK(ins.bill[0].kind_name == "joint");
  CHECK(ins.bill[0].count == 6);
  CHECK(ins.bill[0].in_kit == 8);
  CHECK(ins.bill[1].kind_name == "5-way splitter");
  CHECK(ins.bill[1].count == 1);
  CHECK(ins.bill[2].count == 1);
  CHECK(ins.bill[2].labels == std::vector<std::string>{"S2"});
  CHECK(ins.bill[3].kind_name == "H splitter");
  CHECK(ins.bill[3].count == 0);
}

TEST_CASE("assembly_steps names bones and the rest angles that matter", "[assembly_steps]") {
  Plan plan = test::branching_test_plan();
  JointAngles a;
  a.bend_a = 35.0 * std::numbers::pi / 180.0;
  a.twist2 = -90.0 * std::numbers::pi / 180.0;
  plan.parts[5].rest_rotation = joint_rotation(a);
  a = {};
  a.bend_b = 0.5 * std::numbers::pi / 180.0;  // under the 1 degree tolerance
  plan.parts[7].rest_rotation = joint_rotation(a);

  Skeleton sk;
  for (int i = 0; i < 9; ++i) {
    sk.parents.push_back(i - 1);
    sk.names.push_back("bone" + std::to_string(i));
  }
  auto r = assembly_steps(plan, &sk);
  REQUIRE(r.ok());
  const AssemblyStep& j4 = r->steps[2];
  REQUIRE(j4.label == "J4");
  CHECK(j4.bone == "bone5");
  CHECK(j4.text == "Plug joint J4 into outlet 1 of 5-way splitter S1. It drives the bone \"bone5\".");
  CHECK(j4.set_rest);
  CHECK(j4.rest_text ==
        "Set J4 to its rest pose: bend A to 35°, twist 2 to -90° (leave the other angles at 0°).");
  CHECK(r->steps[5].label == "J5");
  CHECK_FALSE(r->steps[5].set_rest);
  CHECK(r->steps[5].rest_text.empty());
  CHECK(r->steps[1].text.find("branches at \"bone1\"") != std::string::npos);
}

TEST_CASE("rest angles put twist ring 1 at zero and reproduce the rest rotation", "[assembly_steps]") {
  Plan plan = test::branching_test_plan();
  for (double a : {-1.2, 0.0, 0.7})
    for (double b : {-1.3, 0.0, 0.4})
      for (double c : {-2.5, 0.0, 3.0}) {
        plan.parts[0].rest_rotation = joint_rotation({0.4, a, b, c});
        auto r = assembly_steps(plan);
        REQUIRE(r.ok());
        CHECK(r->steps[0].rest.twist1 == 0.0);
        CHECK(joint_rotation(r->steps[0].rest).angularDistance(plan.parts[0].rest_rotation) < 1e-9);
      }
}

TEST_CASE("rest angles of a joint without twist ring 2 (the DIY joint) turn ring 1, and the drawing agrees",
          "[assembly_steps]") {
  Plan plan = test::branching_test_plan();
  plan.kit.joint.has_angle = {true, true, true, false};
  for (double t : {-2.5, 0.0, 0.9})
    for (double a : {-1.2, 0.0, 0.7})
      for (double b : {-1.3, 0.0, 0.4}) {
        plan.parts[0].rest_rotation = joint_rotation({t, a, b, 0.0});
        auto r = assembly_steps(plan);
        REQUIRE(r.ok());
        CHECK(r->steps[0].rest.twist2 == 0.0);
        CHECK(r->steps[0].rest.twist1 == Approx(t).margin(1e-9));
        CHECK(joint_rotation(r->steps[0].rest).angularDistance(plan.parts[0].rest_rotation) < 1e-9);
        CHECK(r->steps[0].rest_text.find("twist 2") == std::string::npos);
        auto layout = device_layout(plan);
        REQUIRE(layout.ok());
        CHECK(layout->parts[0].angles.twist1 == Approx(t).margin(1e-9));  // the picture turns the same ring
      }
}
