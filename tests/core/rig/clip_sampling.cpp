// clip_sampling: each interpolation mode against values worked out by hand, clamping, and the base pose.
#include <cmath>
#include <cstdint>

#include <catch2/catch.hpp>
#include <numbers>

#include "core/rig/clip_sampling.h"
#include "axis_rotation.h"
#include "core/rig/forward_kinematics.h"

using namespace tangible;

namespace {

Track make_track(TrackPath path, Interpolation interp, std::vector<double> times, std::vector<Eigen::Vector4d> values,
                 int joint = 0) {
  Track t;
  t.joint = joint;
  t.path = path;
  t.interpolation = interp;
  t.times = std::move(times);
  t.values = std::move(values);
  return t;
}

Eigen::Vector4d quat(const Eigen::Quaterniond& q) { return Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()); }
using test::about_z;

Pose base_pose(int joints) {
  Pose p;
  p.local.resize(joints);
  for (int j = 0; j < joints; ++j) p.local[j].translation = Eigen::Vector3d(j, 0, 0);
  return p;
}

}  // namespace

TEST_CASE("sample_clip: tracks with no keys or joints out of range leave the base pose", "[clip_sampling]") {
  Clip clip;
  clip.tracks.push_back(make_track(TrackPath::kTranslation, Interpolation::kLinear, {}, {}, 0));
  clip.tracks.push_back(make_track(TrackPath::kTranslation, Interpolation::kLinear, {0.0}, {Eigen::Vector4d(5, 5, 5, 0)}, 7));
  clip.tracks.push_back(make_track(TrackPath::kTranslation, Interpolation::kLinear, {0.0}, {Eigen::Vector4d(5, 5, 5, 0)}, -1));
  const Pose base = base_pose(2);
  Pose out;
  sample_clip(clip, 0.5, base, out);
  REQUIRE(out.local.size() == 2);
  CHECK(out.local[0].translation == base.local[0].translation);
  CHECK(out.local[1].translation == base.local[1].translation);
}

TEST_CASE("sample_track: a single key holds at every time", "[clip_sampling]") {
  const Track t = make_track(TrackPath::kScale, Interpolation::kCubicSpline, {2.0},
                             {Eigen::Vector4d(9, 9, 9, 0), Eigen::Vector4d(1, 2, 3, 0), Eigen::Vector4d(9, 9, 9, 0)});
  for (double time : {-1.0, 2.0, 5.0}) CHECK(sample_track(t, time).head<3>() == Eigen::Vector3d(1, 2, 3));
}

TEST_CASE("sample_track LINEAR: lerp for translation, clamped outside the keys", "[clip_sampling]") {
  const Track t = make_track(TrackPath::kTranslation, Interpolation::kLinear, {1.0, 3.0},
                             {Eigen::Vector4d(0, 0, 0, 0), Eigen::Vector4d(4, -2, 8, 0)});
  CHECK((sample_track(t, 2.0).head<3>() - Eigen::Vector3d(2, -1, 4)).norm() < 1e-12);
  CHECK((sample_track(t, 1.5).head<3>() - Eigen::Vector3d(1, -0.5, 2)).norm() < 1e-12);
  CHECK(sample_track(t, 0.0).head<3>() == Eigen::Vector3d(0, 0, 0));
  CHECK(sample_track(t, 9.0).head<3>() == Eigen::Vector3d(4, -2, 8));
  CHECK(sample_track(t, 9.0).w() == 0.0);
}

TEST_CASE("sample_track LINEAR: slerp along the shorter arc for rotation", "[clip_sampling]") {
  // Keys 0 and 120 degrees about z, the second stored with the opposite sign: the shorter arc passes 60.
  const Track t = make_track(TrackPath::kRotation, Interpolation::kLinear, {0.0, 1.0},
                             {quat(about_z(0.0)), -quat(about_z(2.0 * std::numbers::pi / 3.0))});
  const Eigen::Vector4d q = sample_track(t, 0.5);
  CHECK(std::abs(q.norm() - 1.0) < 1e-12);
  CHECK(quat_angle(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()), about_z(std::numbers::pi / 3.0)) < 1e-9);
  // A quarter of the way: 30 degrees (constant angular speed, not a normalised lerp).
  const Eigen::Vector4d q4 = sample_track(t, 0.25);
  CHECK(quat_angle(Eigen::Quaterniond(q4.w(), q4.x(), q4.y(), q4.z()), about_z(std::numbers::pi / 6.0)) < 1e-9);
}

TEST_CASE("sample_track STEP: the last key at or before t", "[clip_sampling]") {
  const Track t = make_track(TrackPath::kTranslation, Interpolation::kStep, {0.0, 1.0, 2.0},
                             {Eigen::Vector4d(1, 0, 0, 0), Eigen::Vector4d(2, 0, 0, 0), Eigen::Vector4d(3, 0, 0, 0)});
  CHECK(sample_track(t, 0.99).x() == 1.0);
  CHECK(sample_track(t, 1.0).x() == 2.0);
  CHECK(sample_track(t, 1.7).x() == 2.0);
  CHECK(sample_track(t, 2.5).x() == 3.0);
}

TEST_CASE("sample_track CUBICSPLINE: the glTF Hermite spline with tangents scaled by the interval", "[clip_sampling]") {
  // Keys (in-tangent, value, out-tangent): at t = 0 value 0, out-tangent 1; at t = 2 value 1, in-tangent -1.
  const Track t = make_track(TrackPath::kTranslation, Interpolation::kCubicSpline, {0.0, 2.0},
                             {Eigen::Vector4d(7, 0, 0, 0), Eigen::Vector4d(0, 0, 0, 0), Eigen::Vector4d(1, 0, 0, 0),
                              Eigen::Vector4d(-1, 0, 0, 0), Eigen::Vector4d(1, 0, 0, 0), Eigen::Vector4d(7, 0, 0, 0)});
  // u = 0.25, dt = 2: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875
  // p = 0 + 2 * 0.140625 * 1 + 0.15625 * 1 + 2 * (-0.046875) * (-1) = 0.53125
  CHECK(std::abs(sample_track(t, 0.5).x() - 0.53125) < 1e-12);
  CHECK(sample_track(t, 0.0).x() == 0.0);  // tangents of the outer keys are not values
  CHECK(sample_track(t, 3.0).x() == 1.0);
  // Rotation splines are normalised.
  const Track r = make_track(TrackPath::kRotation, Interpolation::kCubicSpline, {0.0, 1.0},
                             {Eigen::Vector4d::Zero(), quat(about_z(0.0)), Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(),
                              quat(about_z(1.0)), Eigen::Vector4d::Zero()});
  CHECK(std::abs(sample_track(r, 0.5).norm() - 1.0) < 1e-12);
  const Eigen::Vector4d q = sample_track(r, 0.5);
  CHECK(quat_angle(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()), about_z(0.5)) < 1e-9);  // symmetric: halfway
}

TEST_CASE("sample_clip: animated paths replace the base, the rest is kept", "[clip_sampling]") {
  Skeleton s;
  s.names = {"a", "b"};
  s.parents = {-1, 0};
  s.gltf_nodes = {0, 1};
  s.bind_local.resize(2);
  s.default_local.resize(2);
  s.default_local[1].translation = Eigen::Vector3d(0, 1, 0);
  s.default_local[1].scale = Eigen::Vector3d(2, 2, 2);
  s.root_parent_world.assign(2, Eigen::Matrix4d::Identity());
  s.deforming = {1, 1};
  Clip clip;
  clip.tracks.push_back(make_track(TrackPath::kRotation, Interpolation::kLinear, {0.0, 1.0},
                                   {quat(about_z(0.0)), quat(about_z(1.0))}, 1));
  const Pose p = sample_clip(s, clip, 0.5);
  CHECK(p.local[1].translation == Eigen::Vector3d(0, 1, 0));
  CHECK(p.local[1].scale == Eigen::Vector3d(2, 2, 2));
  CHECK(quat_angle(p.local[1].rotation, about_z(0.5)) < 1e-9);
  CHECK(p.local[0].rotation.coeffs() == Eigen::Quaterniond::Identity().coeffs());
}

TEST_CASE("sample_track with a search hint: the same value for any hint, at keys, between them and outside",
          "[clip_sampling]") {
  // Repeated key times, a key interval of zero length, and every interpolation; hints out of range, stale, or
  // carried along increasing and decreasing times.
  const std::vector<double> times = {0.0, 0.5, 0.5, 1.0, 2.0, 2.0, 3.5};
  std::vector<Eigen::Vector4d> values, cubic_values;
  for (size_t i = 0; i < times.size(); ++i) {
    values.push_back(quat(about_z(0.7 * i)));
    for (int k = 0; k < 3; ++k) cubic_values.push_back(Eigen::Vector4d(i + k, -1.0 * i, 0.5 * k, 0));
  }
  const std::vector<Track> tracks = {
      make_track(TrackPath::kRotation, Interpolation::kLinear, times, values),
      make_track(TrackPath::kRotation, Interpolation::kStep, times, values),
      make_track(TrackPath::kTranslation, Interpolation::kLinear, times, values),
      make_track(TrackPath::kScale, Interpolation::kCubicSpline, times, cubic_values)};
  std::vector<double> queries = {-1.0, 4.0};
  for (double t = -0.25; t <= 3.75; t += 0.125) queries.push_back(t);
  queries.insert(queries.end(), times.begin(), times.end());
  for (const Track& track : tracks) {
    size_t carried = 0;
    for (double t : queries) {
      const Eigen::Vector4d expected = sample_track(track, t);
      for (size_t hint : {size_t{0}, size_t{1}, size_t{2}, size_t{5}, size_t{6}, size_t{100}, SIZE_MAX - 1}) {
        size_t cursor = hint;
        CHECK(sample_track(track, t, &cursor) == expected);
      }
      CHECK(sample_track(track, t, &carried) == expected);
    }
  }
  // sample_clip with hints, times forwards then backwards, against sample_clip without.
  Clip clip;
  clip.tracks = tracks;
  for (size_t k = 0; k < clip.tracks.size(); ++k) clip.tracks[k].joint = static_cast<int>(k);
  const Pose base = base_pose(4);
  std::vector<size_t> cursors;  // sized by the first call
  std::vector<double> sweep = queries;
  sweep.insert(sweep.end(), queries.rbegin(), queries.rend());
  for (double t : sweep) {
    Pose with, without;
    sample_clip(clip, t, base, with, cursors);
    sample_clip(clip, t, base, without);
    CHECK(cursors.size() == clip.tracks.size());
    for (int j = 0; j < 4; ++j) {
      CHECK(with.local[j].rotation.coeffs() == without.local[j].rotation.coeffs());
      CHECK(with.local[j].translation == without.local[j].translation);
      CHECK(with.local[j].scale == without.local[j].scale);
    }
  }
}
