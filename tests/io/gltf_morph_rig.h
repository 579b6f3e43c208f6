// A small generated rig with blend shapes, for the writer's and the importer's morph tests: two joints, three
// parts (a body box outside every group, a head box = morph group 0 "Head" with three targets carrying
// position and normal deltas, a tail box = group 1 "Tail" with two targets and position deltas only) and
// two clips ("talk": a rotation track and weight tracks on both groups, LINEAR and CUBICSPLINE; "blink":
// weight tracks only, STEP).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/rig/rig.h"

namespace tangible::test {

inline Rig make_morph_rig() {
  Rig rig;
  Skeleton& s = rig.skeleton;
  s.names = {"root", "neck"};
  s.parents = {-1, 0};
  s.gltf_nodes = {0, 1};
  Trs neck;
  neck.translation = Eigen::Vector3d(0, 1, 0);
  s.bind_local = {Trs{}, neck};
  s.default_local = s.bind_local;
  s.root_parent_world.assign(2, Eigen::Matrix4d::Identity());
  s.deforming = {1, 1};

  // Three boxes of 8 corners: body at y 0..1 on the root, head at y 1..1.5 on the neck, tail behind the body
  // on the root. Vertices 0-7 body, 8-15 head, 16-23 tail.
  SkinnedMesh& m = rig.mesh;
  const int nv = 24;
  m.positions.resize(nv, 3);
  m.normals.resize(nv, 3);
  m.joints.setZero(nv, kMaxInfluences);
  m.weights.setZero(nv, kMaxInfluences);
  const Eigen::Vector3f centre[3] = {{0, 0.5f, 0}, {0, 1.25f, 0}, {0, 0.4f, -0.8f}};
  const Eigen::Vector3f half[3] = {{0.3f, 0.5f, 0.2f}, {0.2f, 0.25f, 0.2f}, {0.05f, 0.05f, 0.3f}};
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < 8; ++c) {
      const int v = b * 8 + c;
      const Eigen::Vector3f sign((c & 1) ? 1.f : -1.f, (c & 2) ? 1.f : -1.f, (c & 4) ? 1.f : -1.f);
      m.positions.row(v) = (centre[b] + sign.cwiseProduct(half[b])).transpose();
      m.normals.row(v) = sign.normalized().transpose();
      m.joints(v, 0) = b == 1 ? 1 : 0;
      m.weights(v, 0) = 1.0f;
    }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const char* names[3] = {"body", "head", "tail"};
  for (int b = 0; b < 3; ++b) {
    MeshPart part;
    part.name = names[b];
    part.base_color = Eigen::Vector4f(0.2f + 0.3f * b, 0.5f, 0.8f - 0.3f * b, 1);
    part.first_index = static_cast<uint32_t>(m.indices.size());
    for (const auto& q : quads)
      for (int k : {0, 1, 2, 0, 2, 3}) m.indices.push_back(static_cast<uint32_t>(b * 8 + q[k]));
    part.index_count = static_cast<uint32_t>(m.indices.size()) - part.first_index;
    m.parts.push_back(part);
  }

  // Group 0: the head, three expressions (each moves the corners differently; normal deltas tilt them).
  MorphGroup head;
  head.name = "Head";
  head.first_vertex = 8;
  head.vertex_count = 8;
  const char* expressions[3] = {"Smile", "Frown", "MouthOpen"};
  for (int k = 0; k < 3; ++k) {
    MorphTarget t;
    t.name = expressions[k];
    t.position_deltas.resize(8, 3);
    t.normal_deltas.resize(8, 3);
    for (int c = 0; c < 8; ++c) {
      t.position_deltas.row(c) << 0.01f * (k + 1) * ((c & 1) ? 1.f : -1.f), 0.02f * std::sin(float(c + k)),
          (k == 2 && (c & 2) == 0) ? -0.05f : 0.003f * c;
      t.normal_deltas.row(c) << 0.1f * k, (c & 4) ? 0.05f : -0.05f, 0.02f * c;
    }
    head.targets.push_back(t);
  }
  head.default_weights = {0.0f, 0.25f, 0.0f};
  // Group 1: the tail, two shapes, position deltas only.
  MorphGroup tail;
  tail.name = "Tail";
  tail.first_vertex = 16;
  tail.vertex_count = 8;
  for (int k = 0; k < 2; ++k) {
    MorphTarget t;
    t.name = k == 0 ? "Curl" : "Wag";
    t.position_deltas.resize(8, 3);
    for (int c = 0; c < 8; ++c)
      t.position_deltas.row(c) << (k == 1 ? 0.1f : 0.0f) * ((c & 4) ? 1.f : 0.f), (k == 0 ? 0.15f : 0.0f) * ((c & 4) ? 1.f : 0.f), 0;
    tail.targets.push_back(t);
  }
  tail.default_weights = {0.0f, 0.0f};
  m.morphs = {head, tail};

  // Clips.
  Clip talk;
  talk.name = "talk";
  Track nod;
  nod.joint = 1;
  nod.times = {0.0, 0.5, 1.0};
  for (double a : {0.0, 0.3, 0.0})
    nod.values.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())).coeffs());
  talk.tracks = {nod};
  WeightTrack face;  // LINEAR, 4 keys x 3 targets
  face.group = 0;
  face.times = {0.0, 0.25, 0.75, 1.0};
  face.values = {0, 0.25f, 0, 1, 0, 0.5f, 0, 1, 0.2f, 0, 0, 0};
  WeightTrack wag;  // CUBICSPLINE, 3 keys x (in-tangent, value, out-tangent) x 2 targets
  wag.group = 1;
  wag.interpolation = Interpolation::kCubicSpline;
  wag.times = {0.0, 0.5, 1.0};
  wag.values = {0, 0, 0, 0, 1, 1,   // key 0
                2, -1, 1, 0.5f, 0, 0,  // key 1
                0, 0, 0.3f, 0, 0, 0};  // key 2
  talk.weight_tracks = {face, wag};
  talk.key_times = {0.0, 0.25, 0.5, 0.75, 1.0};
  talk.duration = 1.0;
  Clip blink;
  blink.name = "blink";
  WeightTrack snap;
  snap.group = 0;
  snap.interpolation = Interpolation::kStep;
  snap.times = {0.0, 0.1, 0.2};
  snap.values = {0, 0, 0, 0, 0, 1, 0, 0, 0};
  blink.weight_tracks = {snap};
  blink.key_times = snap.times;
  blink.duration = 0.2;
  rig.clips = {talk, blink};
  return rig;
}

}  // namespace tangible::test
