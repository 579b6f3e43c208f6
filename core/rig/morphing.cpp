#include "core/rig/morphing.h"

#include <algorithm>
#include <cassert>

namespace tangible {

void morph_bind_vertices(const SkinnedMesh& mesh, const std::vector<float>& weights_in, VertexRows3f& positions,
                         VertexRows3f* normals) {
  positions = mesh.positions;
  if (normals) *normals = mesh.normals;
  const bool given = static_cast<int>(weights_in.size()) == mesh.morph_channel_count();
  const std::vector<float> weights = given ? weights_in : default_morph_weights(mesh.morphs);
  int channel = 0;
  for (const MorphGroup& g : mesh.morphs) {
    for (const MorphTarget& target : g.targets) {
      const float w = weights[channel++];
      if (w == 0.0f) continue;
      positions.middleRows(g.first_vertex, g.vertex_count) += w * target.position_deltas;
      if (normals && target.normal_deltas.rows() == g.vertex_count)
        normals->middleRows(g.first_vertex, g.vertex_count) += w * target.normal_deltas;
    }
    if (normals)
      for (int v = g.first_vertex; v < g.first_vertex + g.vertex_count; ++v) {
        const float len = normals->row(v).norm();
        normals->row(v) = len > 0 ? Eigen::RowVector3f(normals->row(v) / len) : mesh.normals.row(v);
      }
  }
}

void sample_weight_track(const WeightTrack& track, int n, double t, float* out) {
  const auto& times = track.times;
  assert(!times.empty() && n > 0);
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  // Start of key i's values (the middle of its three blocks for CUBICSPLINE).
  auto value = [&](size_t i) { return track.values.data() + (cubic ? 3 * i + 1 : i) * n; };
  if (times.size() == 1 || t <= times.front()) return void(std::copy_n(value(0), n, out));
  if (t >= times.back()) return void(std::copy_n(value(times.size() - 1), n, out));
  const size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double t0 = times[i], dt = times[i + 1] - t0;
  const double u = (t - t0) / dt;
  const float* v0 = value(i);
  const float* v1 = value(i + 1);
  switch (track.interpolation) {
    case Interpolation::kStep:
      std::copy_n(v0, n, out);
      break;
    case Interpolation::kLinear:
      for (int k = 0; k < n; ++k) out[k] = static_cast<float>((1.0 - u) * v0[k] + u * v1[k]);
      break;
    case Interpolation::kCubicSpline: {
      const float* b0 = v0 + n;  // out-tangent of key i
      const float* a1 = v1 - n;  // in-tangent of key i + 1
      const double u2 = u * u, u3 = u2 * u;
      for (int k = 0; k < n; ++k)
        out[k] = static_cast<float>((2 * u3 - 3 * u2 + 1) * v0[k] + dt * (u3 - 2 * u2 + u) * b0[k] +
                                    (-2 * u3 + 3 * u2) * v1[k] + dt * (u3 - u2) * a1[k]);
      break;
    }
  }
}

void sample_clip_weights(const std::vector<MorphGroup>& groups, const Clip& clip, double t,
                         std::vector<float>& weights) {
  weights = default_morph_weights(groups);
  for (const WeightTrack& track : clip.weight_tracks) {
    if (track.times.empty() || track.group < 0 || track.group >= static_cast<int>(groups.size())) continue;
    const int n = static_cast<int>(groups[track.group].targets.size());
    const size_t per_key = track.interpolation == Interpolation::kCubicSpline ? 3u * n : static_cast<size_t>(n);
    if (n == 0 || track.values.size() != per_key * track.times.size()) continue;  // malformed: defaults stay
    sample_weight_track(track, n, t, weights.data() + first_morph_channel(groups, track.group));
  }
}

}  // namespace tangible
