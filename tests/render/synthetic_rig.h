// A small rig built in code for render tests: a vertical tube of rings around a chain of joints, each
// vertex weighted to up to 8 joints (so both influence sets of the shader are exercised).
#pragma once

#include <cmath>
#include <numbers>

#include "core/rig/rig.h"

namespace tangible::test {

inline Rig make_tube_rig(int joints = 10, int rings = 40, int segments = 16) {
  Rig rig;
  rig.source_path = "synthetic-tube";
  Skeleton& s = rig.skeleton;
  const double bone = 0.2;
  for (int j = 0; j < joints; ++j) {
    s.names.push_back("joint" + std::to_string(j));
    s.parents.push_back(j - 1);
    s.gltf_nodes.push_back(j);
    Trs t;
    t.translation = j == 0 ? Eigen::Vector3d(0, 0.1, 0) : Eigen::Vector3d(0, bone, 0);
    s.bind_local.push_back(t);
    s.default_local.push_back(t);
    s.root_parent_world.push_back(Eigen::Matrix4d::Identity());
    s.deforming.push_back(j + 1 < joints ? 1 : 0);  // the tip joint is a control bone
  }
  const double height = bone * (joints - 1);
  SkinnedMesh& m = rig.mesh;
  const int nv = rings * segments;
  m.positions.resize(nv, 3);
  m.normals.resize(nv, 3);
  m.joints.setZero(nv, kMaxInfluences);
  m.weights.setZero(nv, kMaxInfluences);
  for (int r = 0; r < rings; ++r) {
    const double y = 0.1 + height * r / (rings - 1);
    for (int k = 0; k < segments; ++k) {
      const int v = r * segments + k;
      const double a = 2 * std::numbers::pi * k / segments;
      m.positions.row(v) << float(0.08 * std::cos(a)), float(y), float(0.08 * std::sin(a));
      m.normals.row(v) << float(std::cos(a)), 0.0f, float(std::sin(a));
      // Gaussian falloff over the nearest joints; up to 8 influences.
      const double along = (y - 0.1) / bone;
      double sum = 0;
      int used = 0;
      for (int j = 0; j < joints - 1 && used < kMaxInfluences; ++j) {
        const double d = along - (j + 0.5);
        if (std::abs(d) > 3.0) continue;
        const double w = std::exp(-d * d) + 1e-3 * k;  // uneven weights around the ring
        m.joints(v, used) = static_cast<uint16_t>(j);
        m.weights(v, used) = static_cast<float>(w);
        sum += w;
        ++used;
      }
      for (int i = 0; i < used; ++i) m.weights(v, i) = static_cast<float>(m.weights(v, i) / sum);
    }
  }
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const uint32_t a = r * segments + k, b = r * segments + (k + 1) % segments;
      const uint32_t c = a + segments, d = b + segments;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  MeshPart part;
  part.name = "tube";
  part.index_count = static_cast<uint32_t>(m.indices.size());
  part.base_color = Eigen::Vector4f(0.2f, 0.6f, 0.3f, 1.0f);
  m.parts.push_back(part);
  return rig;
}

// A pose bending every joint about z and twisting about y by the given angles (radians).
inline Pose bent_pose(const Skeleton& s, double bend, double twist) {
  Pose p;
  p.local = s.bind_local;
  for (int j = 0; j < s.joint_count(); ++j)
    p.local[j].rotation = Eigen::AngleAxisd(bend * (1 + 0.1 * j), Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitY());
  p.local[0].translation += Eigen::Vector3d(0.05, 0.0, -0.02);
  return p;
}

}  // namespace tangible::test
