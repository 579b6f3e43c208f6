// A synthetic rig and plan for the pose-space tests and benchmark: a branching skeleton of #J joints,
// a chain of joint parts driving #C of them through random pre/post rotations, and #S sample poses in
// which every bone's rotation is a smooth function of two hidden parameters (a, b). The plan's device
// rotations reach the driven bones exactly, so a sample's key is its own driven rotations.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/device/plan.h"
#include "core/rig/rig.h"
#include "core/rig/transform.h"
#include "random_draws.h"

namespace tangible::test {

struct PoseSpaceFixture {
  Rig rig;
  Plan plan;
  std::vector<Eigen::Vector2d> params;          // #S hidden (a, b) of each sample
  std::vector<Eigen::Vector3d> axis_a, axis_b;  // #J rotation-vector gradients (radians per unit a, b)
  std::vector<int> driven;                      // #C joints with a joint part

  // Local rotation of joint j at parameters (a, b): bind * exp(a axis_a + b axis_b) (+ a small curve).
  Eigen::Quaterniond rotation(int j, const Eigen::Vector2d& ab) const {
    const Eigen::Vector3d w = ab.x() * axis_a[j] + ab.y() * axis_b[j] + 0.3 * ab.x() * ab.y() * axis_b[j];
    return (rig.skeleton.bind_local[j].rotation * Eigen::Quaterniond(rotation_exp(w))).normalized();
  }

  // The device rotations that make the driven bones reach `local` (#J): R = pre^-1 q post^-1.
  std::vector<Eigen::Quaterniond> device_for(const std::vector<Eigen::Quaterniond>& local) const {
    std::vector<Eigen::Quaterniond> r(plan.parts.size(), Eigen::Quaterniond::Identity());
    for (size_t p = 0; p < plan.parts.size(); ++p) {
      const PlanPart& part = plan.parts[p];
      if (part.kind == PartKind::kJoint)
        r[p] = (part.pre.conjugate() * local[part.joint] * part.post.conjugate()).normalized();
    }
    return r;
  }
};

// Not called random_rotation: tests/core/reduction_test_rigs.h has an inline function of that name and
// signature with another body, and the two in one test executable broke the one-definition rule (the
// linker kept one copy for every call it did not inline, so at -O0/-O1 this fixture silently drew other
// rotations and other samples than at -O3).
inline Eigen::Quaterniond random_fixture_rotation(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d axis = test::draw_vector3(u, rng).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(max_angle * std::abs(u(rng)), axis));
}

// joints >= 2, 1 <= controlled < joints, samples >= 0. Joint 0 is the root.
inline PoseSpaceFixture make_pose_space_fixture(int joints, int controlled, int samples, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseSpaceFixture f;
  Skeleton& sk = f.rig.skeleton;
  for (int j = 0; j < joints; ++j) {
    // Mostly chains with some branching: parent is the previous joint, or sometimes an earlier one.
    const int parent =
        j == 0 ? -1 : (j % 7 == 0 ? static_cast<int>((j - 1) * 0.5 * (1 + u(rng)) * 0.5) : j - 1);
    sk.parents.push_back(parent);
    sk.names.push_back("j" + std::to_string(j));
    sk.gltf_nodes.push_back(j + 1);
    Trs t;
    if (j == 0) {
      t.translation = Eigen::Vector3d::Zero();
    } else {
      const Eigen::Vector2d yz = test::draw_vector2(u, rng);
      t.translation = Eigen::Vector3d(0.1, 0.02 * yz.x(), 0.02 * yz.y());
    }
    t.rotation = random_fixture_rotation(rng, 0.4);
    sk.bind_local.push_back(t);
    sk.default_local.push_back(t);
    sk.root_parent_world.push_back(Eigen::Matrix4d::Identity());
    sk.deforming.push_back(1);
    f.axis_a.push_back(0.6 * test::draw_vector3(u, rng));
    f.axis_b.push_back(0.6 * test::draw_vector3(u, rng));
  }
  // Driven joints: spread over the skeleton (never the root: it is placed by the sample).
  for (int k = 0; k < controlled; ++k) f.driven.push_back(1 + k * (joints - 1) / controlled);
  f.plan.kit.joints = controlled;
  for (int k = 0; k < controlled; ++k) {
    PlanPart p;
    p.kind = PartKind::kJoint;
    p.label = "J" + std::to_string(k + 1);
    p.parent = k - 1;
    p.joint = f.driven[k];
    p.pre = random_fixture_rotation(rng, 3.0);
    p.post = random_fixture_rotation(rng, 3.0);
    p.rest_rotation = (p.pre.conjugate() * sk.bind_local[p.joint].rotation * p.post.conjugate()).normalized();
    f.plan.parts.push_back(p);
  }
  f.rig.clips.resize(1);
  f.rig.clips[0].name = "synthetic";
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector2d ab = test::draw_vector2(u, rng);
    f.params.push_back(ab);
    SamplePose sp;
    sp.clip = 0;
    sp.time = 0.1 * s;
    sp.pose.local = sk.bind_local;
    std::vector<Eigen::Quaterniond> truth(joints), reached(joints);
    for (int j = 0; j < joints; ++j) {
      truth[j] = f.rotation(j, ab);
      sp.pose.local[j].rotation = truth[j];
      reached[j] = sk.bind_local[j].rotation;
    }
    for (int d : f.driven) reached[d] = truth[d];
    f.rig.samples.push_back(sp);
    PlanSample ps;
    ps.clip = 0;
    ps.clip_name = "synthetic";
    ps.time = sp.time;
    ps.device_rotations = f.device_for(truth);
    ps.local_rotations = reached;
    f.plan.samples.push_back(ps);
  }
  return f;
}

}  // namespace tangible::test
