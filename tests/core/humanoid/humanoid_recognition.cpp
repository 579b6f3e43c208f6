#include "core/humanoid/humanoid_recognition.h"

#include "humanoid_test_rigs.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::HumanoidNaming;

TEST_CASE("humanoid recognition: an empty or tiny skeleton is not a humanoid", "[humanoid]") {
  std::string why;
  CHECK_FALSE(recognize_humanoid(Skeleton{}, &why).is_humanoid());
  CHECK_FALSE(why.empty());
  Skeleton two = test::make_test_humanoid();
  two.names.resize(2), two.parents.resize(2), two.gltf_nodes.resize(2), two.bind_local.resize(2);
  two.default_local.resize(2), two.root_parent_world.resize(2), two.deforming.resize(2);
  CHECK_FALSE(recognize_humanoid(two).is_humanoid());
  CHECK_FALSE(check_humanoid(Skeleton{}, HumanoidMap{}));
}

TEST_CASE("humanoid recognition: a map missing required bones fails the check and names them", "[humanoid]") {
  const Skeleton sk = test::make_test_humanoid();
  HumanoidMap m = recognize_humanoid(sk);
  REQUIRE(m.is_humanoid());
  m.joint(HumanBone::kLeftHand) = -1;
  std::string why;
  CHECK_FALSE(check_humanoid(sk, m, &why));
  CHECK(why.find("leftHand") != std::string::npos);
  CHECK(missing_required_bones(m) == "leftHand");
  m = recognize_humanoid(sk);
  m.joint(HumanBone::kLeftHand) = m.joint(HumanBone::kRightHand);  // one joint, two bones
  CHECK_FALSE(check_humanoid(sk, m));
}

TEST_CASE("humanoid recognition: every naming convention maps the same joints", "[humanoid]") {
  for (HumanoidNaming naming :
       {HumanoidNaming::kMixamo, HumanoidNaming::kVroid, HumanoidNaming::kUnreal, HumanoidNaming::kBlender,
        HumanoidNaming::kBlenderDef, HumanoidNaming::kUpperCamelDot, HumanoidNaming::kBiped,
        HumanoidNaming::kUnnamed}) {
    for (double arms : {0.0, 45.0}) {
      test::TestHumanoidOptions o;
      o.naming = naming, o.arm_down_degrees = arms;
      const Skeleton sk = test::make_test_humanoid(o);
      std::string why;
      const HumanoidMap m = recognize_humanoid(sk, &why);
      INFO(sk.names[6] << " arms down " << arms << ": " << why);
      REQUIRE(m.is_humanoid());
      CHECK(m.source ==
            (naming == HumanoidNaming::kUnnamed ? HumanoidSource::kTopology : HumanoidSource::kNames));
      CHECK(missing_required_bones(m).empty());
      CHECK(m.joint(HumanBone::kHips) == test::kTestHips);
      CHECK(m.joint(HumanBone::kHead) == test::kTestHead);
      CHECK(m.joint(HumanBone::kNeck) == 3);
      CHECK(m.joint(HumanBone::kSpine) == 1);
      CHECK(m.joint(HumanBone::kChest) == 2);
      for (bool left : {true, false}) {
        const HumanBone sh = left ? HumanBone::kLeftShoulder : HumanBone::kRightShoulder;
        const HumanBone ua = left ? HumanBone::kLeftUpperArm : HumanBone::kRightUpperArm;
        const HumanBone hd = left ? HumanBone::kLeftHand : HumanBone::kRightHand;
        const HumanBone ul = left ? HumanBone::kLeftUpperLeg : HumanBone::kRightUpperLeg;
        const HumanBone ft = left ? HumanBone::kLeftFoot : HumanBone::kRightFoot;
        const HumanBone toes = left ? HumanBone::kLeftToes : HumanBone::kRightToes;
        CHECK(m.joint(sh) == test::test_side_joint(left, 0));
        CHECK(m.joint(ua) == test::test_side_joint(left, 1));
        CHECK(m.joint(hd) == test::test_side_joint(left, 3));
        CHECK(m.joint(ul) == test::test_side_joint(left, 5));
        CHECK(m.joint(ft) == test::test_side_joint(left, 7));
        CHECK(m.joint(toes) == test::test_side_joint(left, 8));
      }
      // Fingers are not mapped (they stay at rest).
      for (int b = static_cast<int>(HumanBone::kLeftThumbMetacarpal); b < kHumanBoneCount; ++b)
        CHECK(m.joints[b] == -1);
    }
  }
}

TEST_CASE("humanoid recognition: humanoid names on a horizontal body are a quadruped, not a humanoid",
          "[humanoid]") {
  for (HumanoidNaming naming : {HumanoidNaming::kMixamo, HumanoidNaming::kUnnamed}) {
    test::TestHumanoidOptions o;
    o.naming = naming;
    o.root = Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitX()).toRotationMatrix();
    std::string why;
    CHECK_FALSE(recognize_humanoid(test::make_test_humanoid(o), &why).is_humanoid());
    INFO(why);
    CHECK(why.find("from up") != std::string::npos);
  }
}

TEST_CASE("humanoid recognition: wings, a long tail, front legs named as legs are refused", "[humanoid]") {
  Skeleton sk = test::make_test_humanoid();
  REQUIRE(recognize_humanoid(sk).is_humanoid());
  auto add = [](Skeleton& s, const std::string& name, int parent, const Eigen::Vector3d& offset) {
    s.names.push_back(name);
    s.parents.push_back(parent);
    s.gltf_nodes.push_back(static_cast<int>(s.gltf_nodes.size()));
    Trs t;
    t.translation = offset;
    s.bind_local.push_back(t);
    s.default_local.push_back(t);
    s.root_parent_world.push_back(Eigen::Matrix4d::Identity());
    s.deforming.push_back(1);
    return s.joint_count() - 1;
  };
  {
    Skeleton w = sk;
    int j = add(w, "wing_upper_L", 2, {0.1, 0.1, -0.1});
    add(w, "wing_fore_L", j, {0.5, 0.2, 0});
    std::string why;
    CHECK_FALSE(recognize_humanoid(w, &why).is_humanoid());
    CHECK(why.find("wings") != std::string::npos);
  }
  {
    Skeleton t = sk;  // a tail of 1.5 m (legs are 0.87 m)
    int j = test::kTestHips;
    for (int k = 0; k < 6; ++k) j = add(t, "tail" + std::to_string(k + 1), j, {0, -0.02, -0.25});
    std::string why;
    CHECK_FALSE(recognize_humanoid(t, &why).is_humanoid());
    CHECK(why.find("extra limb") != std::string::npos);
  }
  {
    test::TestHumanoidOptions o;
    o.naming = HumanoidNaming::kBlender;
    Skeleton f = test::make_test_humanoid(o);
    for (std::string& n : f.names)  // a horse's "front" legs where the arms are
      if (n.find("arm") != std::string::npos) n = "Front" + n;
    CHECK_FALSE(recognize_humanoid(f).is_humanoid());
  }
}

TEST_CASE("humanoid recognition: a humanoid whose left and right names are swapped is refused",
          "[humanoid]") {
  test::TestHumanoidOptions o;
  o.naming = HumanoidNaming::kVroid;
  Skeleton sk = test::make_test_humanoid(o);
  for (int k = 0; k < 5; ++k)
    std::swap(sk.names[test::test_side_joint(true, k)], sk.names[test::test_side_joint(false, k)]);
  std::string why;
  CHECK_FALSE(recognize_humanoid(sk, &why).is_humanoid());
  CHECK(why.find("opposite sides") != std::string::npos);
}

namespace {

// Appends a joint named `name` under `parent`, `offset` from it (world = local here: the test rigs' frames
// are identity without odd_frames).
int append_joint(Skeleton& sk, const std::string& name, int parent, const Eigen::Vector3d& offset) {
  sk.names.push_back(name);
  sk.parents.push_back(parent);
  sk.gltf_nodes.push_back(static_cast<int>(sk.gltf_nodes.size()));
  Trs t;
  t.translation = offset;
  sk.bind_local.push_back(t);
  sk.default_local.push_back(t);
  sk.root_parent_world.push_back(Eigen::Matrix4d::Identity());
  sk.deforming.push_back(1);
  return static_cast<int>(sk.names.size()) - 1;
}

}  // namespace

TEST_CASE(
    "humanoid recognition: the extra bones of real exports (end bones, fingers, twist, IK, hair) change "
    "nothing",
    "[humanoid]") {
  using V = Eigen::Vector3d;
  for (HumanoidNaming naming : {HumanoidNaming::kMixamo, HumanoidNaming::kVroid, HumanoidNaming::kUnreal}) {
    test::TestHumanoidOptions o;
    o.naming = naming;
    Skeleton sk = test::make_test_humanoid(o);
    const HumanoidMap plain = recognize_humanoid(sk);
    REQUIRE(plain.is_humanoid());
    for (bool left : {true, false}) {
      const double x = left ? 1.0 : -1.0;
      const int hand = test::test_side_joint(left, 3), upper_arm = test::test_side_joint(left, 1);
      const int toes = test::test_side_joint(left, 8), thigh = test::test_side_joint(left, 5);
      if (naming == HumanoidNaming::kMixamo) {
        const std::string side = left ? "Left" : "Right";
        int j = append_joint(sk, "mixamorig:" + side + "HandThumb1", hand, V(x * 0.02, 0, 0.03));
        j = append_joint(sk, "mixamorig:" + side + "HandThumb2", j, V(x * 0.02, 0, 0.02));
        append_joint(sk, "mixamorig:" + side + "HandThumb4", j, V(x * 0.02, 0, 0.01));
        append_joint(sk, "mixamorig:" + side + "Toe_End", toes, V(0, 0, 0.06));
      } else if (naming == HumanoidNaming::kVroid) {
        const std::string side = left ? "L" : "R";
        append_joint(sk, "J_Sec_" + side + "_Bust1", 2, V(x * 0.08, 0, 0.1));
        append_joint(sk, "J_Bip_" + side + "_Thumb1", hand, V(x * 0.02, 0, 0.03));
        append_joint(sk, "J_Adj_" + side + "_FaceEye", test::kTestHead, V(x * 0.03, 0.05, 0.08));
        int j = append_joint(sk, "J_Sec_" + side + "_SkirtBack0_01", 0, V(x * 0.1, -0.05, -0.1));
        append_joint(sk, "J_Sec_" + side + "_SkirtBack0_02", j, V(0, -0.2, -0.02));
      } else {
        const std::string side = left ? "l" : "r";
        append_joint(sk, "upperarm_twist_01_" + side, upper_arm, V(x * 0.12, 0, 0));
        append_joint(sk, "thigh_twist_01_" + side, thigh, V(0, -0.2, 0));
        append_joint(sk, "thumb_01_" + side, hand, V(x * 0.02, 0, 0.03));
      }
    }
    if (naming == HumanoidNaming::kMixamo) {
      append_joint(sk, "mixamorig:HeadTop_End", test::kTestHead, V(0, 0.18, 0));
    } else if (naming == HumanoidNaming::kVroid) {
      int j = append_joint(sk, "J_Sec_Hair1_01", test::kTestHead, V(0, 0.15, -0.05));
      append_joint(sk, "J_Sec_Hair1_02", j, V(0, -0.1, -0.05));
    } else {
      // Unreal: IK bones hang off a separate root at the origin.
      const int root = append_joint(sk, "ik_foot_root", -1, V(0, 0, 0));
      append_joint(sk, "ik_foot_l", root, V(0.1, 0.08, 0));
      append_joint(sk, "ik_foot_r", root, V(-0.1, 0.08, 0));
      const int hand_root = append_joint(sk, "ik_hand_root", -1, V(0, 0, 0));
      append_joint(sk, "ik_hand_gun", hand_root, V(-0.7, 1.45, 0));
    }
    std::string why;
    const HumanoidMap m = recognize_humanoid(sk, &why);
    INFO(sk.names[6] << ": " << why);
    REQUIRE(m.is_humanoid());
    for (int b = 0; b < kHumanBoneCount; ++b) {
      INFO(human_bone_name(static_cast<HumanBone>(b)));
      CHECK(m.joints[b] == plain.joints[b]);
    }
  }
}
