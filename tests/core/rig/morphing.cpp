// The CPU morph reference (morph_bind_vertices) and weight-track sampling (sample_weight_track,
// sample_clip_weights) against values worked out by hand; the edge cases first.
#include <cmath>

#include <catch2/catch.hpp>

#include "core/rig/morphing.h"

using namespace tangible;

namespace {

using Rows3f = VertexRows3f;

// Five vertices: 0 outside every group, 1-2 in group "A" (two targets: A0 with normal deltas, A1 without),
// 3-4 in group "B" (one target with normal deltas). Channels: 0 = A0, 1 = A1, 2 = B0. Defaults: A0 0.5
// (A1 has none given: 0), B0 1. All values are exact in binary so that expected positions are exact.
SkinnedMesh morphing_test_mesh() {
  SkinnedMesh m;
  m.positions.resize(5, 3);
  m.positions << 0, 0, 0,  //
      1, 0, 0,             //
      0, 1, 0,             //
      0, 0, 1,             //
      1, 1, 1;
  m.normals.resize(5, 3);
  m.normals.rowwise() = Eigen::RowVector3f(0, 0, 1);
  MorphGroup a;
  a.name = "A";
  a.first_vertex = 1;
  a.vertex_count = 2;
  MorphTarget a0{"A0", Rows3f(2, 3), Rows3f(2, 3)};
  a0.position_deltas << 0.5f, 0, 0, 0, 0.25f, 0;
  a0.normal_deltas << 1, 0, -1, 0, 2, 0;
  MorphTarget a1{"A1", Rows3f(2, 3), Rows3f(0, 3)};
  a1.position_deltas << 0, 1, 0, 0, 0, -2;
  a.targets = {a0, a1};
  a.default_weights = {0.5f};
  MorphGroup b;
  b.name = "B";
  b.first_vertex = 3;
  b.vertex_count = 2;
  MorphTarget b0{"B0", Rows3f(2, 3), Rows3f(2, 3)};
  b0.position_deltas << 1, 2, 3, 0, 0, 0;
  b0.normal_deltas << 0, 3, -1, 0, 0, -2;
  b.targets = {b0};
  b.default_weights = {1.0f};
  m.morphs = {a, b};
  return m;
}

void check_row(const Rows3f& m, int row, float x, float y, float z, float tolerance = 0.0f) {
  INFO("row " << row << ": got " << m.row(row) << ", want " << x << " " << y << " " << z);
  CHECK(std::abs(m(row, 0) - x) <= tolerance);
  CHECK(std::abs(m(row, 1) - y) <= tolerance);
  CHECK(std::abs(m(row, 2) - z) <= tolerance);
}

constexpr float kHalfSqrt2 = 0.70710678f;

}  // namespace

TEST_CASE("morph channels: numbering over groups, and defaults", "[morphing]") {
  CHECK(morph_channel_count({}) == 0);
  CHECK(default_morph_weights({}).empty());
  const SkinnedMesh m = morphing_test_mesh();
  CHECK(m.morph_channel_count() == 3);
  CHECK(first_morph_channel(m.morphs, 0) == 0);
  CHECK(first_morph_channel(m.morphs, 1) == 2);
  // A target beyond the group's default_weights defaults to 0.
  CHECK(default_morph_weights(m.morphs) == std::vector<float>{0.5f, 0.0f, 1.0f});
}

TEST_CASE("morph_bind_vertices: a mesh without groups is copied", "[morphing]") {
  SkinnedMesh m = morphing_test_mesh();
  m.morphs.clear();
  m.normals.row(2) << 0, 0, 2;  // not unit: copied, not renormalised
  Rows3f p, n;
  morph_bind_vertices(m, {}, p, &n);
  CHECK(p == m.positions);
  CHECK(n == m.normals);
  SECTION("an empty mesh gives empty outputs") {
    const SkinnedMesh empty;
    Rows3f p2(3, 3), n2(3, 3);
    morph_bind_vertices(empty, {}, p2, &n2);
    CHECK(p2.rows() == 0);
    CHECK(n2.rows() == 0);
  }
}

TEST_CASE("morph_bind_vertices: zero weights leave the mesh as it is", "[morphing]") {
  const SkinnedMesh m = morphing_test_mesh();
  Rows3f p, n;
  morph_bind_vertices(m, {0.0f, 0.0f, 0.0f}, p, &n);
  CHECK(p == m.positions);
  CHECK((n - m.normals).cwiseAbs().maxCoeff() <= 1e-7f);  // unit normals renormalised: rounding at most
}

TEST_CASE("morph_bind_vertices: empty weights are the defaults", "[morphing]") {
  const SkinnedMesh m = morphing_test_mesh();
  Rows3f p, n, p_explicit, n_explicit;
  morph_bind_vertices(m, {}, p, &n);
  // A0 at 0.5, A1 at 0 (no default given), B0 at 1.
  check_row(p, 0, 0, 0, 0);
  check_row(p, 1, 1.25f, 0, 0);
  check_row(p, 2, 0, 1.125f, 0);
  check_row(p, 3, 1, 2, 4);
  check_row(p, 4, 1, 1, 1);
  check_row(n, 4, 0, 0, -1);  // (0, 0, 1) + (0, 0, -2)
  morph_bind_vertices(m, {0.5f, 0.0f, 1.0f}, p_explicit, &n_explicit);
  CHECK(p == p_explicit);
  CHECK(n == n_explicit);
}

TEST_CASE("morph_bind_vertices: weights outside [0, 1] extrapolate linearly, as glTF leaves them", "[morphing]") {
  const SkinnedMesh m = morphing_test_mesh();
  Rows3f p, n;
  morph_bind_vertices(m, {0.5f, 2.0f, -0.5f}, p, &n);
  check_row(p, 1, 1.25f, 2, 0);       // (1, 0, 0) + 0.5 (0.5, 0, 0) + 2 (0, 1, 0)
  check_row(p, 2, 0, 1.125f, -4);     // (0, 1, 0) + 0.5 (0, 0.25, 0) + 2 (0, 0, -2)
  check_row(p, 3, -0.5f, -1, -0.5f);  // (0, 0, 1) - 0.5 (1, 2, 3)
  SECTION("normals: the weighted deltas added, then renormalised") {
    check_row(n, 1, kHalfSqrt2, 0, kHalfSqrt2, 1e-6f);   // (0.5, 0, 0.5): A1 has no normal deltas
    check_row(n, 2, 0, kHalfSqrt2, kHalfSqrt2, 1e-6f);   // (0, 1, 1)
    check_row(n, 3, 0, -kHalfSqrt2, kHalfSqrt2, 1e-6f);  // (0, -1.5, 1.5)
    check_row(n, 4, 0, 0, 1);                            // (0, 0, 2)
    for (int v = 0; v < 5; ++v) CHECK(std::abs(n.row(v).norm() - 1.0f) < 1e-6f);
  }
  SECTION("vertices outside every group are untouched") {
    check_row(p, 0, 0, 0, 0);
    check_row(n, 0, 0, 0, 1);
  }
}

TEST_CASE("morph_bind_vertices: a morphed normal of zero length falls back to the bind normal", "[morphing]") {
  const SkinnedMesh m = morphing_test_mesh();
  Rows3f p, n;
  morph_bind_vertices(m, {0.0f, 0.0f, 0.5f}, p, &n);  // vertex 4: (0, 0, 1) + 0.5 (0, 0, -2) = 0
  check_row(n, 4, 0, 0, 1);
  check_row(n, 3, 0, 0.94868330f, 0.31622777f, 1e-6f);  // (0, 1.5, 0.5) / |.|
}

TEST_CASE("morph_bind_vertices: normals may be left out", "[morphing]") {
  const SkinnedMesh m = morphing_test_mesh();
  Rows3f p, p_with, n_with;
  morph_bind_vertices(m, {1.0f, 1.0f, 1.0f}, p, nullptr);
  morph_bind_vertices(m, {1.0f, 1.0f, 1.0f}, p_with, &n_with);
  CHECK(p == p_with);
  check_row(p, 1, 1.5f, 1, 0);
}

TEST_CASE("morph_bind_vertices: the sum over many targets, against a per-vertex loop", "[morphing]") {
  // Three groups of 32 targets over a 60-vertex mesh, with vertices 0-4 and 55-59 in no group.
  SkinnedMesh m;
  m.positions.resize(60, 3);
  m.normals.resize(60, 3);
  for (int v = 0; v < 60; ++v) {
    m.positions.row(v) << 0.1f * v, std::sin(0.3f * v), 1.0f;
    m.normals.row(v) = Eigen::RowVector3f(std::cos(0.2f * v), 0.5f, std::sin(0.2f * v)).normalized();
  }
  for (int g = 0; g < 3; ++g) {
    MorphGroup group;
    group.first_vertex = 5 + 17 * g;
    group.vertex_count = 17 - g;  // leaves gaps between groups
    for (int k = 0; k < 32; ++k) {
      MorphTarget t;
      t.position_deltas.resize(group.vertex_count, 3);
      t.normal_deltas.resize(k % 3 == 0 ? 0 : group.vertex_count, 3);
      for (int i = 0; i < group.vertex_count; ++i) {
        t.position_deltas.row(i) << 0.01f * k, -0.02f * i, 0.005f * (g + 1);
        if (t.normal_deltas.rows()) t.normal_deltas.row(i) << 0.1f * std::sin(float(k + i)), 0.05f * g, -0.1f;
      }
      group.targets.push_back(t);
    }
    m.morphs.push_back(group);
  }
  std::vector<float> w(96);
  for (int c = 0; c < 96; ++c) w[c] = c % 5 == 0 ? 0.0f : 0.9f * std::sin(0.7f * c);  // negatives too
  Rows3f p, n;
  morph_bind_vertices(m, w, p, &n);
  for (int v = 0; v < 60; ++v) {
    Eigen::Vector3d ep = m.positions.row(v).transpose().cast<double>();
    Eigen::Vector3d en = m.normals.row(v).transpose().cast<double>();
    for (int g = 0; g < 3; ++g) {
      const MorphGroup& group = m.morphs[g];
      if (v < group.first_vertex || v >= group.first_vertex + group.vertex_count) continue;
      for (int k = 0; k < 32; ++k) {
        const MorphTarget& t = group.targets[k];
        ep += w[32 * g + k] * t.position_deltas.row(v - group.first_vertex).transpose().cast<double>();
        if (t.normal_deltas.rows())
          en += w[32 * g + k] * t.normal_deltas.row(v - group.first_vertex).transpose().cast<double>();
      }
      en.normalize();
    }
    INFO("vertex " << v);
    CHECK((p.row(v).transpose().cast<double>() - ep).norm() < 1e-5);
    CHECK((n.row(v).transpose().cast<double>() - en).norm() < 1e-5);
  }
}

// ---- Weight tracks ---------------------------------------------------------------------------------------

TEST_CASE("sample_weight_track: a single key is constant", "[morphing]") {
  WeightTrack track;
  track.interpolation = Interpolation::kLinear;
  track.times = {2.0};
  track.values = {0.25f, -1.0f};
  float out[2] = {9, 9};
  for (double t : {-5.0, 2.0, 10.0}) {
    sample_weight_track(track, 2, t, out);
    CHECK(out[0] == 0.25f);
    CHECK(out[1] == -1.0f);
  }
  track.interpolation = Interpolation::kCubicSpline;  // in-tangent, value, out-tangent
  track.values = {7.0f, 7.0f, 0.25f, -1.0f, 8.0f, 8.0f};
  sample_weight_track(track, 2, 3.0, out);
  CHECK(out[0] == 0.25f);
  CHECK(out[1] == -1.0f);
}

TEST_CASE("sample_weight_track: STEP holds a key's values until the next key", "[morphing]") {
  WeightTrack track;
  track.interpolation = Interpolation::kStep;
  track.times = {0.0, 1.0, 3.0};
  track.values = {0.0f, 1.0f, 0.5f, 0.25f, 1.0f, 0.0f};
  const struct {
    double t;
    float w0, w1;
  } cases[] = {{-1.0, 0, 1}, {0.0, 0, 1}, {0.999, 0, 1}, {1.0, 0.5f, 0.25f}, {2.9, 0.5f, 0.25f},
               {3.0, 1, 0},  {10.0, 1, 0}};
  for (const auto& c : cases) {
    float out[2];
    sample_weight_track(track, 2, c.t, out);
    INFO("t = " << c.t);
    CHECK(out[0] == c.w0);
    CHECK(out[1] == c.w1);
  }
}

TEST_CASE("sample_weight_track: LINEAR interpolates between keys and clamps outside them", "[morphing]") {
  WeightTrack track;
  track.interpolation = Interpolation::kLinear;
  track.times = {0.0, 1.0, 3.0};
  track.values = {0.0f, 1.0f, 0.5f, 0.25f, 1.0f, 0.0f};
  const struct {
    double t;
    float w0, w1;
  } cases[] = {{-1.0, 0, 1},       {0.0, 0, 1},         {0.5, 0.25f, 0.625f}, {1.0, 0.5f, 0.25f},
               {2.0, 0.75f, 0.125f}, {2.5, 0.875f, 0.0625f}, {3.0, 1, 0},          {4.0, 1, 0}};
  for (const auto& c : cases) {
    float out[2];
    sample_weight_track(track, 2, c.t, out);
    INFO("t = " << c.t);
    CHECK(out[0] == Approx(c.w0).margin(1e-7));
    CHECK(out[1] == Approx(c.w1).margin(1e-7));
  }
}

TEST_CASE("sample_weight_track: CUBICSPLINE is glTF's Hermite spline over in-tangents, values, out-tangents",
          "[morphing]") {
  // Keys at 1, 3, 4 s, two targets. Per key #T in-tangents a, #T values v, #T out-tangents b. The first
  // in-tangent and the last out-tangent are never used (9 and 7 show it if they were).
  WeightTrack track;
  track.interpolation = Interpolation::kCubicSpline;
  track.times = {1.0, 3.0, 4.0};
  track.values = {9, 9, /* v0 */ 0, 1, /* b0 */ 1, 0,     //
                  /* a1 */ 0.5f, -1, /* v1 */ 1, 0, /* b1 */ 0, 4,  //
                  /* a2 */ 2, 0, /* v2 */ 0, 0, 7, 7};
  // p(u) = h00 v_k + dt h10 b_k + h01 v_k+1 + dt h11 a_k+1, u = (t - t_k) / dt.
  //   t = 2   (u = 0.5, dt = 2): h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = -0.125
  //   t = 1.5 (u = 0.25, dt = 2): h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875
  //   t = 3.5 (u = 0.5, dt = 1)
  const struct {
    double t;
    float w0, w1;
  } cases[] = {{0.0, 0, 1},          // before the first key: its value, not its in-tangent
               {1.0, 0, 1},
               {1.5, 0.390625f, 0.9375f},  // 2 (0.140625) + 0.15625 - 2 (0.046875) 0.5;  0.84375 + 2 (0.046875)
               {2.0, 0.625f, 0.75f},       // 2 (0.125) + 0.5 - 2 (0.125) 0.5;  0.5 + 2 (0.125)
               {3.0, 1, 0},
               {3.5, 0.25f, 0.5f},  // 0.5 - 0.125 (2);  0.125 (4)
               {4.0, 0, 0},
               {6.0, 0, 0}};  // after the last key: its value, not its out-tangent
  for (const auto& c : cases) {
    float out[2];
    sample_weight_track(track, 2, c.t, out);
    INFO("t = " << c.t);
    CHECK(out[0] == Approx(c.w0).margin(1e-6));
    CHECK(out[1] == Approx(c.w1).margin(1e-6));
  }
}

TEST_CASE("sample_clip_weights: defaults, overwritten by the clip's tracks of their group", "[morphing]") {
  const SkinnedMesh m = morphing_test_mesh();
  Clip clip;
  std::vector<float> w{1, 2, 3, 4};
  SECTION("a rig without morphs has no weights") {
    sample_clip_weights({}, clip, 0.0, w);
    CHECK(w.empty());
  }
  SECTION("a clip without weight tracks gives the defaults") {
    sample_clip_weights(m.morphs, clip, 1.0, w);
    CHECK(w == std::vector<float>{0.5f, 0.0f, 1.0f});
  }
  SECTION("tracks of groups that do not exist, or without keys, are ignored") {
    WeightTrack bad;
    bad.group = 2;
    bad.times = {0.0};
    bad.values = {1.0f};
    WeightTrack empty;
    empty.group = 0;
    clip.weight_tracks = {bad, empty};
    sample_clip_weights(m.morphs, clip, 1.0, w);
    CHECK(w == std::vector<float>{0.5f, 0.0f, 1.0f});
  }
  SECTION("a track writes its group's channels only") {
    WeightTrack b;
    b.group = 1;
    b.interpolation = Interpolation::kLinear;
    b.times = {0.0, 2.0};
    b.values = {0.0f, 1.0f};
    WeightTrack a;
    a.group = 0;
    a.interpolation = Interpolation::kStep;
    a.times = {0.0, 1.0};
    a.values = {0.1f, 0.2f, 0.3f, 0.4f};
    clip.weight_tracks = {b, a};
    sample_clip_weights(m.morphs, clip, 0.5, w);
    CHECK(w == std::vector<float>{0.1f, 0.2f, 0.25f});
    sample_clip_weights(m.morphs, clip, 1.0, w);
    CHECK(w == std::vector<float>{0.3f, 0.4f, 0.5f});
  }
}
