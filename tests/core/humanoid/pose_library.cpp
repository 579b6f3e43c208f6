#include "core/humanoid/pose_library.h"

#include <set>

#include "core/humanoid/humanoid_body.h"
#include "core/humanoid/humanoid_recognition.h"
#include "core/rig/forward_kinematics.h"
#include "humanoid_test_rigs.h"
#include "test_support.h"

using namespace tangible;

namespace {

int library_pose_index(std::string_view name) {
  for (int i = 0; i < library_pose_count(); ++i)
    if (library_pose_name(i) == name) return i;
  return -1;
}

Eigen::MatrixX3d library_positions(const Skeleton& sk, const Pose& pose) {
  Matrix4dVector world;
  forward_kinematics(sk, pose, world);
  return joint_positions(world);
}

}  // namespace

TEST_CASE("pose library: nothing for a map that is not a humanoid", "[humanoid]") {
  const Skeleton sk = test::make_test_humanoid();
  CHECK(library_sample_poses(sk, HumanoidMap{}).empty());
  CHECK(library_pose_name(-1).empty());
  CHECK(library_pose_name(library_pose_count()).empty());
}

TEST_CASE("pose library: at least 40 named poses, whole-body turns among them", "[humanoid]") {
  REQUIRE(library_pose_count() >= 40);
  std::set<std::string_view> names;
  for (int i = 0; i < library_pose_count(); ++i) names.insert(library_pose_name(i));
  CHECK(static_cast<int>(names.size()) == library_pose_count());
  for (const char* n : {"walk-contact-left",
                        "run-push-left",
                        "sit-chair",
                        "crouch",
                        "kneel-left",
                        "jump-air",
                        "reach-up",
                        "reach-forward",
                        "reach-side-left",
                        "wave-right",
                        "point-forward-right",
                        "punch-right",
                        "kick-front-right",
                        "look-left",
                        "lean-left",
                        "turn-left",
                        "arms-crossed",
                        "hands-on-hips",
                        "bow",
                        "fall-forward",
                        "lie-back",
                        "roll-tucked"})
    CHECK(names.count(n) == 1);
}

TEST_CASE("pose library: full poses, bones the library does not name stay at their rest", "[humanoid]") {
  const Skeleton sk = test::make_test_humanoid();
  const HumanoidMap m = recognize_humanoid(sk);
  REQUIRE(m.is_humanoid());
  const std::vector<SamplePose> poses = library_sample_poses(sk, m);
  REQUIRE(static_cast<int>(poses.size()) == library_pose_count());
  const int finger = test::test_side_joint(true, 4);
  int moved_hands = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    REQUIRE(static_cast<int>(poses[i].pose.local.size()) == sk.joint_count());
    CHECK(poses[i].clip == -1);
    CHECK(poses[i].time == static_cast<double>(i));
    CHECK(quat_angle(poses[i].pose.local[finger].rotation, sk.default_local[finger].rotation) < 1e-9);
    CHECK((poses[i].pose.local[finger].translation - sk.default_local[finger].translation).norm() < 1e-12);
    const int hand = m.joint(HumanBone::kLeftHand);
    moved_hands += quat_angle(poses[i].pose.local[hand].rotation, sk.default_local[hand].rotation) > 1e-3;
  }
  CHECK(moved_hands == 0);  // the hand follows the lower arm: wrists are at rest too
}

TEST_CASE("pose library: the same pose on T-pose, A-pose and odd-frame rests", "[humanoid]") {
  test::TestHumanoidOptions t, a, odd;
  a.arm_down_degrees = 45.0;
  odd.odd_frames = true, odd.arm_down_degrees = 20.0;
  const Skeleton st = test::make_test_humanoid(t), sa = test::make_test_humanoid(a),
                 so = test::make_test_humanoid(odd);
  const std::vector<SamplePose> pt = library_sample_poses(st, recognize_humanoid(st));
  const std::vector<SamplePose> pa = library_sample_poses(sa, recognize_humanoid(sa));
  const std::vector<SamplePose> po = library_sample_poses(so, recognize_humanoid(so));
  REQUIRE(pt.size() == pa.size());
  REQUIRE(pt.size() == po.size());
  const double diag = bind_diagonal(st);
  for (size_t i = 0; i < pt.size(); ++i) {
    INFO(library_pose_name(static_cast<int>(i)));
    const Eigen::MatrixX3d xt = library_positions(st, pt[i].pose), xa = library_positions(sa, pa[i].pose),
                           xo = library_positions(so, po[i].pose);
    CHECK((xt - xa).rowwise().norm().maxCoeff() < 1e-6 * diag);
    CHECK((xt - xo).rowwise().norm().maxCoeff() < 1e-6 * diag);
  }
}

TEST_CASE("pose library: standing poses keep the feet on the rest ground, turns and falls turn the body",
          "[humanoid]") {
  test::TestHumanoidOptions o;
  o.arm_down_degrees = 45.0;
  const Skeleton sk = test::make_test_humanoid(o);
  const HumanoidMap m = recognize_humanoid(sk);
  const std::vector<SamplePose> poses = library_sample_poses(sk, m);
  const Eigen::MatrixX3d rest = library_positions(sk, bind_pose(sk));
  const int lf = m.joint(HumanBone::kLeftFoot), rf = m.joint(HumanBone::kRightFoot);
  const int hips = m.joint(HumanBone::kHips), head = m.joint(HumanBone::kHead);
  const double ground = rest.col(1).minCoeff();
  for (int i = 0; i < library_pose_count(); ++i) {
    const Eigen::MatrixX3d x = library_positions(sk, poses[i].pose);
    CHECK(x.col(1).minCoeff() >= ground - 1e-9);  // nothing below the ground
  }
  {
    const Eigen::MatrixX3d x = library_positions(sk, poses[library_pose_index("stand")].pose);
    CHECK(std::abs(x(lf, 1) - rest(lf, 1)) < 1e-3);
    CHECK(std::abs(x(rf, 1) - rest(rf, 1)) < 1e-3);
    CHECK(x(m.joint(HumanBone::kLeftHand), 1) < rest(m.joint(HumanBone::kLeftHand), 1) - 0.1);  // arms down
  }
  {
    const Eigen::MatrixX3d x = library_positions(sk, poses[library_pose_index("turn-around")].pose);
    // The left upper leg is now on the rest's right.
    CHECK(x(m.joint(HumanBone::kLeftUpperLeg), 0) < 0.0);
  }
  {
    const Eigen::MatrixX3d x = library_positions(sk, poses[library_pose_index("lie-back")].pose);
    CHECK(std::abs(x(head, 1) - x(hips, 1)) < 0.1);  // the body is horizontal
    CHECK(x(head, 2) < x(hips, 2));                  // lying on the back: head behind
  }
  {
    const Eigen::MatrixX3d x = library_positions(sk, poses[library_pose_index("bow")].pose);
    CHECK(x(head, 2) > x(hips, 2) + 0.2);  // head forward of the hips
  }
  {
    const Eigen::MatrixX3d x = library_positions(sk, poses[library_pose_index("jump-air")].pose);
    CHECK(x.col(1).minCoeff() > ground + 0.2);
  }
}

TEST_CASE("humanoid body: a body pose read back from a posed skeleton reproduces it", "[humanoid]") {
  test::TestHumanoidOptions o;
  o.odd_frames = true;
  const Skeleton sk = test::make_test_humanoid(o);
  const HumanoidMap m = recognize_humanoid(sk);
  const HumanoidRest rest = humanoid_rest(sk, m);
  const std::vector<SamplePose> poses = library_sample_poses(sk, m);
  for (const SamplePose& sp : poses) {
    BodyPose bp = body_pose_of(sk, m, rest, sp.pose);
    const Pose again = apply_body_pose(sk, m, rest, bp);
    CHECK((library_positions(sk, again) - library_positions(sk, sp.pose)).rowwise().norm().maxCoeff() < 1e-9);
  }
}
