#include "core/device/device_binding.h"

#include "plan_fixtures.h"
#include "test_support.h"

using namespace tangible;

namespace {

// J1 (base) -> S1 (5-way) -> outlet 0: J2, outlet 2: J3 -> phantom P1 -> J4
Plan small_plan() {
  test::PlanBuilder b(test::default_test_kit());
  const int j1 = b.joint("J1", -1, 0);
  const int s1 = b.splitter("S1", j1, 0, 0);
  b.joint("J2", s1, 0);
  const int j3 = b.joint("J3", s1, 2);
  const int p1 = b.phantom("P1", j3, 0);
  b.joint("J4", p1, 0);
  return b.plan;
}

PhysicalPart joint(uint32_t id, uint32_t parent, int port) {
  return {id, true, PartKind::kJoint, -1, parent, port};
}
PhysicalPart splitter(uint32_t id, int type, uint32_t parent, int port) {
  return {id, true, PartKind::kSplitter, type, parent, port};
}

bool has(const DeviceBinding& b, const std::string& text) {
  for (const auto& d : b.differences)
    if (d == text) return true;
  return false;
}

}  // namespace

TEST_CASE("binding reports what differs", "[device_binding]") {
  const Plan plan = small_plan();
  SECTION("nothing attached") {
    const DeviceBinding b = bind_device(plan, {});
    CHECK_FALSE(b.bound);
    REQUIRE(b.differences.size() == 1);
    CHECK(b.differences[0] == "host: expected joint J1, nothing attached");
  }
  SECTION("a missing joint in a splitter outlet") {
    const DeviceBinding b = bind_device(plan, {joint(10, 0, 0), splitter(11, 0, 10, 0), joint(12, 11, 0)});
    CHECK_FALSE(b.bound);
    CHECK(has(b, "S1 outlet 3: expected joint J3, nothing attached"));
    CHECK(b.differences.size() == 1);  // J4 below the missing J3 is not reported twice
  }
  SECTION("the wrong splitter type and a joint in the wrong outlet") {
    const DeviceBinding b = bind_device(plan, {joint(10, 0, 0), splitter(11, 1, 10, 0)});
    CHECK(has(b, "J1 outlet: expected splitter S1 (5-way), found a Y splitter (id 0000000b)"));
    const DeviceBinding c = bind_device(plan, {joint(10, 0, 0), splitter(11, 0, 10, 0), joint(12, 11, 0),
                                               joint(13, 11, 3), joint(14, 13, 0)});
    CHECK(has(c, "S1 outlet 3: expected joint J3, nothing attached"));
    CHECK(has(c, "S1 outlet 4: a joint (id 0000000d) is attached, the plan has nothing there"));
  }
  SECTION("a part whose type is not known yet") {
    PhysicalPart unknown = joint(10, 0, 0);
    unknown.type_known = false;
    const DeviceBinding b = bind_device(plan, {unknown});
    CHECK_FALSE(b.bound);
    CHECK(b.differences[0].find("waiting for its type") != std::string::npos);
  }
  SECTION("an extra part at the end of a chain") {
    const DeviceBinding b = bind_device(plan, {joint(10, 0, 0), splitter(11, 0, 10, 0), joint(12, 11, 0),
                                               joint(13, 11, 2), joint(14, 13, 0), joint(15, 14, 0)});
    CHECK_FALSE(b.bound);
    CHECK(has(b, "J4 outlet: a joint (id 0000000f) is attached, the plan has nothing there"));
  }
}

TEST_CASE("binding matches the plan tree, phantoms skipped", "[device_binding]") {
  const Plan plan = small_plan();
  // any order of the physical list
  const DeviceBinding b = bind_device(
      plan, {joint(14, 13, 0), joint(12, 11, 0), splitter(11, 0, 10, 0), joint(10, 0, 0), joint(13, 11, 2)});
  INFO((b.differences.empty() ? std::string() : b.differences[0]));
  REQUIRE(b.bound);
  CHECK(b.part_ids == std::vector<uint32_t>{10, 11, 12, 13, 0, 14});
}

TEST_CASE("free joints: only leaf joints where the plan has nothing, only when asked", "[device_binding][morph]") {
  const Plan plan = small_plan();
  const std::vector<PhysicalPart> tree = {joint(10, 0, 0), splitter(11, 0, 10, 0), joint(12, 11, 0),
                                          joint(13, 11, 2), joint(14, 13, 0)};
  BindOptions free;
  free.accept_free_joints = true;
  SECTION("a splitter where the plan has nothing is still a difference") {
    auto parts = tree;
    parts.push_back(splitter(20, 0, 11, 4));
    const DeviceBinding b = bind_device(plan, parts, free);
    CHECK_FALSE(b.bound);
    CHECK(b.free_joints.empty());
  }
  SECTION("a joint with a part plugged into it is not free") {
    auto parts = tree;
    parts.push_back(joint(20, 11, 4));
    parts.push_back(joint(21, 20, 0));
    const DeviceBinding b = bind_device(plan, parts, free);
    CHECK_FALSE(b.bound);
  }
  SECTION("a joint of unknown type is not free yet") {
    auto parts = tree;
    PhysicalPart unknown = joint(20, 11, 4);
    unknown.type_known = false;
    parts.push_back(unknown);
    CHECK_FALSE(bind_device(plan, parts, free).bound);
  }
  SECTION("without the option an extra joint is a difference") {
    auto parts = tree;
    parts.push_back(joint(20, 11, 4));
    const DeviceBinding b = bind_device(plan, parts);
    CHECK_FALSE(b.bound);
    CHECK(b.free_joints.empty());
  }
  SECTION("leaf joints at an empty outlet and below a plan leaf are free, in increasing id") {
    auto parts = tree;
    parts.push_back(joint(31, 11, 4));  // S1 outlet 5: empty in the plan
    parts.push_back(joint(30, 14, 0));  // below J4, a plan leaf
    const DeviceBinding b = bind_device(plan, parts, free);
    INFO((b.differences.empty() ? std::string() : b.differences[0]));
    REQUIRE(b.bound);
    CHECK(b.part_ids == std::vector<uint32_t>{10, 11, 12, 13, 0, 14});
    CHECK(b.free_joints == std::vector<uint32_t>{30, 31});
  }
  SECTION("an empty plan: a joint at the host is free") {
    const DeviceBinding b = bind_device(Plan{}, {joint(40, 0, 0)}, free);
    CHECK(b.bound);
    CHECK(b.free_joints == std::vector<uint32_t>{40});
  }
}
