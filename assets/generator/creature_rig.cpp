#include "creature_rig.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "implicit_surface.h"
#include "membrane.h"
#include "mesh_decimation.h"

namespace tangible::gen {
namespace {

// Tree distance between every two joints (number of parent/child steps).
std::vector<std::vector<int>> hop_distances(const std::vector<int>& parents) {
  const int n = static_cast<int>(parents.size());
  std::vector<std::vector<int>> adjacent(n);
  for (int j = 0; j < n; ++j)
    if (parents[j] >= 0) {
      adjacent[j].push_back(parents[j]);
      adjacent[parents[j]].push_back(j);
    }
  std::vector<std::vector<int>> hops(n, std::vector<int>(n, -1));
  for (int s = 0; s < n; ++s) {
    std::vector<int> queue{s};
    hops[s][s] = 0;
    for (size_t q = 0; q < queue.size(); ++q)
      for (int next : adjacent[queue[q]])
        if (hops[s][next] < 0) {
          hops[s][next] = hops[s][queue[q]] + 1;
          queue.push_back(next);
        }
  }
  return hops;
}

double shape_radius(const Shape& s, const Eigen::Vector3d& p) {
  if (s.kind == Shape::kEllipsoid) return s.radii.minCoeff();
  const Eigen::Vector3d ab = s.b - s.a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return s.ra + t * (s.rb - s.ra);
}

// Skin weights of the body: joints near the closest shape's joint (within two steps in the tree), weighted
// by how much farther their shapes are than the closest one, on the scale of the local thickness.
void skin_body(const Creature& c, const SurfaceMesh& body, WeightedMesh& out) {
  const int nj = c.joint_count();
  const auto hops = hop_distances(c.parents);
  std::vector<int> vertex_part(body.positions.size());
  for (size_t v = 0; v < body.positions.size(); ++v) {
    const Eigen::Vector3d& p = body.positions[v];
    std::vector<double> d(nj, 1e9);
    int best_shape = 0;
    double best = 1e9;
    int carved = -1;  // a carved shape whose surface this is: its part (the skin ignores carved shapes)
    for (size_t s = 0; s < c.shapes.size(); ++s) {
      const double ds = shape_distance(c.shapes[s], p);
      if (c.shapes[s].subtract) {
        if (std::abs(ds) < 0.3 * std::min(c.shapes[s].ra, c.shapes[s].rb)) carved = static_cast<int>(s);
        continue;
      }
      const int j = c.shapes[s].joint;
      d[j] = std::min(d[j], ds);
      if (ds < best) {
        best = ds;
        best_shape = static_cast<int>(s);
      }
    }
    const int jb = c.shapes[best_shape].joint;
    const double sigma = std::max(0.5 * shape_radius(c.shapes[best_shape], p), 1.5 * c.cell);
    std::vector<std::pair<double, int>> candidates;
    for (int j = 0; j < nj; ++j) {
      if (hops[jb][j] < 0 || hops[jb][j] > 2 || d[j] > 1e8) continue;
      const double x = (d[j] - best) / sigma;
      const double w = std::exp(-x * x);
      if (w > 0.02) candidates.emplace_back(-w, j);
    }
    std::sort(candidates.begin(), candidates.end());
    std::array<int, 4> js{-1, -1, -1, -1};
    std::array<double, 4> ws{0, 0, 0, 0};
    double total = 0;
    for (size_t k = 0; k < candidates.size() && k < 4; ++k) total += -candidates[k].first;
    for (size_t k = 0; k < candidates.size() && k < 4; ++k) {
      js[k] = candidates[k].second;
      ws[k] = -candidates[k].first / total;
    }
    out.positions.push_back(p);
    out.normals.push_back(body.normals[v]);
    out.joints.push_back(js);
    out.weights.push_back(ws);
    vertex_part[v] = c.shapes[carved >= 0 ? carved : best_shape].part;
  }
  for (const Eigen::Vector3i& t : body.triangles) {
    out.triangles.push_back(t);
    // Majority part of the corners (the first corner's on a three-way tie).
    const int a = vertex_part[t[0]], b = vertex_part[t[1]], cc = vertex_part[t[2]];
    out.triangle_part.push_back(b == cc ? b : a);
  }
}

Eigen::Quaterniond euler_quat(const Eigen::Vector3d& deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg.z() * kDegree, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(deg.y() * kDegree, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(deg.x() * kDegree, Eigen::Vector3d::UnitX()))
      .normalized();
}

Clip sample_clip(const Creature& c, const ClipSpec& spec, const Skeleton& skeleton) {
  const int nj = c.joint_count();
  std::vector<KeyPose> keys(spec.keys);
  std::vector<double> times(spec.keys);
  for (int k = 0; k < spec.keys; ++k) {
    const double phase = spec.keys > 1 ? double(k) / (spec.keys - 1) : 0.0;
    times[k] = phase * spec.duration;
    keys[k].euler_deg.assign(nj, Eigen::Vector3d::Zero());
    keys[k].weights.assign(c.morphs.size(), 0.0);
    spec.pose(spec.loop && k == spec.keys - 1 ? 0.0 : phase, keys[k]);
  }
  Clip clip;
  clip.name = spec.name;
  clip.key_times = times;
  clip.duration = times.back();
  bool moves_root = false;
  for (const KeyPose& k : keys) moves_root |= !k.root_offset.isZero(0);
  if (moves_root) {
    Track t;
    t.joint = 0;
    t.path = TrackPath::kTranslation;
    t.times = times;
    for (const KeyPose& k : keys) {
      const Eigen::Vector3d p = skeleton.bind_local[0].translation + k.root_offset;
      t.values.emplace_back(p.x(), p.y(), p.z(), 0.0);
    }
    clip.tracks.push_back(t);
  }
  for (int j = 0; j < nj; ++j) {
    bool moves = false;
    for (const KeyPose& k : keys) moves |= !k.euler_deg[j].isZero(0);
    if (!moves) continue;
    Track t;
    t.joint = j;
    t.path = TrackPath::kRotation;
    t.times = times;
    for (const KeyPose& k : keys) {
      const Eigen::Quaterniond q = euler_quat(k.euler_deg[j]);
      t.values.emplace_back(q.x(), q.y(), q.z(), q.w());
    }
    clip.tracks.push_back(t);
  }
  bool moves_weights = false;
  for (const KeyPose& k : keys)
    for (double w : k.weights) moves_weights |= w != 0.0;
  if (moves_weights) {
    WeightTrack w;
    w.group = 0;
    w.times = times;
    for (const KeyPose& k : keys)
      for (double v : k.weights) w.values.push_back(static_cast<float>(std::clamp(v, 0.0, 1.0)));
    clip.weight_tracks.push_back(w);
  }
  return clip;
}

// Area-weighted vertex normals of a triangle mesh (unit; +Y where a vertex has no area around it).
std::vector<Eigen::Vector3d> mesh_normals(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<Eigen::Vector3d> n(positions.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : triangles) {
    const Eigen::Vector3d a = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += a;
  }
  for (Eigen::Vector3d& v : n) v = v.norm() > 0 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitY();
  return n;
}

// The creature's blend shapes as one morph group over every vertex: position offsets from the specs, normal
// offsets = the displaced mesh's normals minus the bind mesh's (both from the triangles, so a vertex whose
// neighbourhood does not move gets exactly zero). Offsets below 1e-7 are written as zero.
MorphGroup body_morphs(const Creature& c, const WeightedMesh& mesh) {
  MorphGroup g;
  g.name = c.name;
  g.first_vertex = 0;
  g.vertex_count = static_cast<int>(mesh.positions.size());
  // A vertex's part: that of the first triangle using it.
  std::vector<int> vertex_part(mesh.positions.size(), -1);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (vertex_part[mesh.triangles[t][k]] < 0) vertex_part[mesh.triangles[t][k]] = mesh.triangle_part[t];
  const std::vector<Eigen::Vector3d> bind_normals = mesh_normals(mesh.positions, mesh.triangles);
  for (const MorphSpec& spec : c.morphs) {
    MorphTarget target;
    target.name = spec.name;
    std::vector<Eigen::Vector3d> moved = mesh.positions;
    target.position_deltas.setZero(g.vertex_count, 3);
    target.normal_deltas.setZero(g.vertex_count, 3);
    for (size_t v = 0; v < moved.size(); ++v) {
      const Eigen::Vector3d d = spec.displacement(mesh.positions[v], vertex_part[v]);
      if (d.norm() < 1e-7) continue;
      moved[v] += d;
      target.position_deltas.row(static_cast<Eigen::Index>(v)) = d.cast<float>().transpose();
    }
    const std::vector<Eigen::Vector3d> moved_normals = mesh_normals(moved, mesh.triangles);
    for (size_t v = 0; v < moved.size(); ++v) {
      const Eigen::Vector3d d = moved_normals[v] - bind_normals[v];
      if (d.norm() >= 1e-7) target.normal_deltas.row(static_cast<Eigen::Index>(v)) = d.cast<float>().transpose();
    }
    g.targets.push_back(std::move(target));
  }
  g.default_weights.assign(g.targets.size(), 0.0f);
  return g;
}

}  // namespace

Rig creature_rig(const Creature& c, RigStats* stats) {
  Rig rig;
  const int nj = c.joint_count();
  Skeleton& s = rig.skeleton;
  s.names = c.names;
  s.parents = c.parents;
  for (int j = 0; j < nj; ++j) {
    s.gltf_nodes.push_back(j);
    Trs t;
    t.translation = c.parents[j] < 0 ? c.positions[j] : Eigen::Vector3d(c.positions[j] - c.positions[c.parents[j]]);
    s.bind_local.push_back(t);
    s.default_local.push_back(t);
    s.root_parent_world.push_back(Eigen::Matrix4d::Identity());
  }
  s.deforming.assign(nj, 0);

  WeightedMesh all;
  const SurfaceMesh body = implicit_surface(c.shapes, c.cell);
  skin_body(c, body, all);
  const size_t meshed_triangles = all.triangles.size();
  if (c.body_triangles > 0) decimate(all, c.body_triangles);
  const size_t body_triangles = all.triangles.size();
  for (const Membrane& m : c.membranes) add_membrane(c, m, c.cell, all);

  // Triangles grouped by part, in part order then original order.
  SkinnedMesh& mesh = rig.mesh;
  const Eigen::Index nv = static_cast<Eigen::Index>(all.positions.size());
  mesh.positions.resize(nv, 3);
  mesh.normals.resize(nv, 3);
  mesh.joints.setZero(nv, kMaxInfluences);
  mesh.weights.setZero(nv, kMaxInfluences);
  for (Eigen::Index v = 0; v < nv; ++v) {
    mesh.positions.row(v) = all.positions[v].cast<float>().transpose();
    mesh.normals.row(v) = all.normals[v].normalized().cast<float>().transpose();
    for (int k = 0; k < 4; ++k)
      if (all.joints[v][k] >= 0) {
        mesh.joints(v, k) = static_cast<uint16_t>(all.joints[v][k]);
        mesh.weights(v, k) = static_cast<float>(all.weights[v][k]);
        s.deforming[all.joints[v][k]] = 1;
      }
  }
  for (size_t p = 0; p < c.parts.size(); ++p) {
    MeshPart part;
    part.name = c.parts[p].name;
    part.base_color = c.parts[p].color;
    part.first_index = static_cast<uint32_t>(mesh.indices.size());
    for (size_t t = 0; t < all.triangles.size(); ++t)
      if (all.triangle_part[t] == static_cast<int>(p))
        for (int k = 0; k < 3; ++k) mesh.indices.push_back(static_cast<uint32_t>(all.triangles[t][k]));
    part.index_count = static_cast<uint32_t>(mesh.indices.size()) - part.first_index;
    if (part.index_count > 0) mesh.parts.push_back(part);
  }
  if (!c.morphs.empty()) mesh.morphs.push_back(body_morphs(c, all));
  for (const ClipSpec& spec : c.clips) rig.clips.push_back(sample_clip(c, spec, s));

  if (stats) {
    stats->meshed_triangles = static_cast<int>(meshed_triangles);
    stats->body_triangles = static_cast<int>(body_triangles);
    stats->membrane_triangles = static_cast<int>(all.triangles.size() - body_triangles);
    double volume = 0;
    for (const Eigen::Vector3i& t : all.triangles)
      volume += all.positions[t[0]].dot(all.positions[t[1]].cross(all.positions[t[2]])) / 6.0;
    stats->signed_volume = volume;
  }
  return rig;
}

}  // namespace tangible::gen
