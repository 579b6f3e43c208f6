// readable_bone_names: bones named "nodeN" get a label a novice reads (issue 29 item 6): the human bone when
// the skeleton is a humanoid, else the bone's place from the tree and the bind positions.
#include "core/humanoid/readable_bone_names.h"

#include <catch2/catch.hpp>

#include "humanoid_test_rigs.h"

using namespace tangible;

TEST_CASE("meaningless_bone_name: generic words with a number, digits and empty names", "[readable_bone_names]") {
  CHECK(meaningless_bone_name(""));
  CHECK(meaningless_bone_name("node11"));
  CHECK(meaningless_bone_name("Node_3"));
  CHECK(meaningless_bone_name("Bone.004"));
  CHECK(meaningless_bone_name("joint 7"));
  CHECK(meaningless_bone_name("42"));
  CHECK_FALSE(meaningless_bone_name("Bone"));  // a bare word is kept as it is
  CHECK_FALSE(meaningless_bone_name("node"));
  CHECK_FALSE(meaningless_bone_name("thigh_R"));
  CHECK_FALSE(meaningless_bone_name("nodeA1"));
  CHECK_FALSE(meaningless_bone_name("b_Spine01_02"));
}

TEST_CASE("readable_bone_names: an empty skeleton, one without a bind pose and meaningful names stay as they are", "[readable_bone_names]") {
  CHECK(readable_bone_names(Skeleton{}).empty());
  Skeleton by_hand;  // names and parents only, no bind pose: nothing to place, the names stay
  by_hand.names = {"node0", "node1"};
  by_hand.parents = {-1, 0};
  CHECK(readable_bone_names(by_hand) == by_hand.names);
  const Skeleton named = test::make_test_humanoid({test::HumanoidNaming::kBlender});
  CHECK(readable_bone_names(named) == named.names);
}

TEST_CASE("readable_bone_names: an unnamed humanoid's bones are called by their human bones", "[readable_bone_names]") {
  test::TestHumanoidOptions o;
  o.naming = test::HumanoidNaming::kUnnamed;
  const Skeleton sk = test::make_test_humanoid(o);
  REQUIRE(sk.names[test::kTestHips] == "node0");
  const std::vector<std::string> names = readable_bone_names(sk);
  REQUIRE(names.size() == sk.names.size());
  CHECK(names[test::kTestHips] == "hips");
  CHECK(names[test::kTestHead] == "head");
  CHECK(names[test::test_side_joint(true, 5)] == "left upper leg");
  CHECK(names[test::test_side_joint(false, 2)] == "right lower arm");
  // The index finger is not a mapped bone: its place, below the left hand.
  CHECK(names[test::test_side_joint(true, 4)] == "left arm, 1st from left hand");
  for (const std::string& n : names) CHECK_FALSE(meaningless_bone_name(n));
}

TEST_CASE("readable_bone_names: a skeleton that is no humanoid gets places from its tree and bind pose",
          "[readable_bone_names]") {
  test::TestHumanoidOptions o;
  o.naming = test::HumanoidNaming::kUnnamed;
  o.leg_scale = 8.0;  // legs eight times too long: not a humanoid
  const Skeleton sk = test::make_test_humanoid(o);
  const std::vector<std::string> names = readable_bone_names(sk);
  CHECK(names[test::kTestHips] == "the root");
  CHECK(names[test::test_side_joint(true, 5)] == "left leg, 1st from the root");
  CHECK(names[test::test_side_joint(true, 6)] == "left leg, 2nd from the root");
  CHECK(names[test::test_side_joint(false, 7)] == "right leg, 3rd from the root");
  for (const std::string& n : names) CHECK_FALSE(meaningless_bone_name(n));
}
