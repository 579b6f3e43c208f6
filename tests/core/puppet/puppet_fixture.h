// A small two-armed rig for the puppet tests: root -> spine -> chest, and on the chest two arms of shoulder,
// elbow, wrist, finger. The plan drives the spine (the base), a splitter sits on the chest, and each arm has
// two joint parts (shoulder, elbow), so there are two chains (ending at the elbows) whose effectors are the
// finger tips; the wrists are filled by interpolation, so the fill moves the effectors. Sample poses are a
// smooth function of two hidden parameters, as in tests/pose_space_fixture.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "core/device/plan.h"
#include "core/rig/rig.h"
#include "core/rig/transform.h"
#include "plan_fixtures.h"
#include "random_draws.h"

namespace tangible::test {

struct PuppetFixture {
  Rig rig;
  Plan plan;
};

inline PuppetFixture make_puppet_fixture(int samples = 12, unsigned seed = 5) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PuppetFixture f;
  Skeleton& sk = f.rig.skeleton;
  struct JointSpec {
    const char* name;
    int parent;
    Eigen::Vector3d t;
  };
  const JointSpec spec[] = {
      {"root", -1, {0, 1, 0}},        {"spine", 0, {0, 0.3, 0}},       {"chest", 1, {0, 0.3, 0}},
      {"shoulder_L", 2, {0.2, 0, 0}}, {"elbow_L", 3, {0.3, 0, 0}},     {"wrist_L", 4, {0.3, 0, 0}},
      {"finger_L", 5, {0.12, 0, 0}},  {"shoulder_R", 2, {-0.2, 0, 0}}, {"elbow_R", 7, {-0.3, 0, 0}},
      {"wrist_R", 8, {-0.3, 0, 0}},   {"finger_R", 9, {-0.12, 0, 0}},
  };
  std::vector<Eigen::Vector3d> axis_a, axis_b;
  for (const JointSpec& j : spec) {
    sk.names.push_back(j.name);
    sk.parents.push_back(j.parent);
    sk.gltf_nodes.push_back(static_cast<int>(sk.gltf_nodes.size()) + 1);
    Trs t;
    t.translation = j.t;
    sk.bind_local.push_back(t);
    sk.default_local.push_back(t);
    sk.root_parent_world.push_back(Eigen::Matrix4d::Identity());
    sk.deforming.push_back(1);
    axis_a.push_back(0.7 * test::draw_vector3(u, rng));
    axis_b.push_back(0.7 * test::draw_vector3(u, rng));
  }
  const int J = sk.joint_count();
  // Parts: J1 spine (base), S1 on the chest, J2 shoulder_L, J3 elbow_L, J4 shoulder_R, J5 elbow_R.
  f.plan.parts.push_back(joint_part("J1", -1, 0, 1));
  PlanPart splitter;
  splitter.kind = PartKind::kSplitter;
  splitter.label = "S1";
  splitter.parent = 0;
  splitter.joint = 2;
  splitter.splitter_type = 0;
  f.plan.parts.push_back(splitter);
  f.plan.parts.push_back(joint_part("J2", 1, 0, 3));
  f.plan.parts.push_back(joint_part("J3", 2, 0, 4));
  f.plan.parts.push_back(joint_part("J4", 1, 1, 7));
  f.plan.parts.push_back(joint_part("J5", 4, 0, 8));
  f.plan.kit.joints = 5;
  f.rig.clips.resize(1);
  f.rig.clips[0].name = "synthetic";
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector2d ab = test::draw_vector2(u, rng);
    SamplePose sp;
    sp.clip = 0;
    sp.time = 0.1 * s;
    sp.pose.local = sk.bind_local;
    std::vector<Eigen::Quaterniond> reached(J);
    for (int j = 0; j < J; ++j) {
      const Eigen::Vector3d w = ab.x() * axis_a[j] + ab.y() * axis_b[j];
      sp.pose.local[j].rotation = Eigen::Quaterniond(rotation_exp(w)).normalized();
      reached[j] = sk.bind_local[j].rotation;
    }
    PlanSample ps;
    ps.clip = 0;
    ps.clip_name = "synthetic";
    ps.time = sp.time;
    ps.device_rotations.assign(f.plan.parts.size(), Eigen::Quaterniond::Identity());
    for (size_t p = 0; p < f.plan.parts.size(); ++p)
      if (f.plan.parts[p].kind == PartKind::kJoint) {
        const int joint = f.plan.parts[p].joint;
        ps.device_rotations[p] = sp.pose.local[joint].rotation;
        reached[joint] = sp.pose.local[joint].rotation;
      }
    ps.local_rotations = reached;
    f.rig.samples.push_back(sp);
    f.plan.samples.push_back(ps);
  }
  return f;
}

}  // namespace tangible::test
