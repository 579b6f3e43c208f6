#include "core/pose_space/pose_space_delaunay.h"

#include "pose_space_helpers.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::fixture_key;
using tangible::test::fixture_samples;
using tangible::test::make_pose_space_fixture;
using tangible::test::PoseSpaceFixture;

namespace {

int nonzero(std::span<const double> w) {
  int n = 0;
  for (double x : w) n += x != 0.0;
  return n;
}

}  // namespace

TEST_CASE("delaunay pose space: sign of a key quaternion does not matter", "[pose_space_delaunay]") {
  const PoseSpaceFixture f = make_pose_space_fixture(20, 4, 12);
  PoseSpaceDelaunay p;
  REQUIRE(p.build(fixture_samples(f)).ok());
  auto key = fixture_key(f, {0.2, 0.1});
  const Eigen::Vector2d a = p.project(key);
  for (auto& q : key) q.coeffs() = -q.coeffs();
  CHECK((p.project(key) - a).norm() < 1e-12);
}

TEST_CASE("delaunay pose space: inside blends 3 samples, outside 2 on the hull", "[pose_space_delaunay]") {
  const PoseSpaceFixture f = make_pose_space_fixture(20, 4, 30, 2);
  PoseSpaceDelaunay p;
  REQUIRE(p.build(fixture_samples(f)).ok());
  REQUIRE(p.triangulation().dimension == 2);
  std::vector<Eigen::Quaterniond> out(20);
  p.query(fixture_key(f, {0.05, -0.05}), out);  // the samples fill [-1, 1]^2: the centre is inside
  CHECK(nonzero(p.last_weights()) == 3);
  for (double w : p.last_weights()) CHECK(w >= 0.0);
  // Far away in (a, b); rotations wrap around, so check that it really projects outside the hull.
  const auto far = fixture_key(f, {6.0, 4.0});
  REQUIRE(delaunay_2d_locate_reference(p.triangulation(), {p.project(far)}) == std::vector<int>{-1});
  p.query(far, out);
  CHECK(nonzero(p.last_weights()) <= 2);
  for (double w : p.last_weights()) CHECK(w >= 0.0);
  // The nearest hull point of a far query is on a hull edge: both samples are hull vertices.
  const auto& hull = p.triangulation().hull;
  for (size_t s = 0; s < p.last_weights().size(); ++s) {
    if (p.last_weights()[s] == 0.0) continue;
    bool on_hull = false;
    for (const auto& e : hull) on_hull |= e[0] == static_cast<int>(s) || e[1] == static_cast<int>(s);
    CHECK(on_hull);
  }
}

TEST_CASE("delaunay pose space: the projection agrees with CGAL's point location", "[pose_space_delaunay]") {
  const PoseSpaceFixture f = make_pose_space_fixture(20, 4, 30, 8);
  PoseSpaceDelaunay p;
  REQUIRE(p.build(fixture_samples(f)).ok());
  std::vector<Eigen::Vector2d> points;
  std::vector<std::vector<double>> weights;
  std::vector<Eigen::Quaterniond> out(20);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d ab(1.4 * std::sin(0.37 * i), 1.4 * std::cos(0.61 * i));
    const auto key = fixture_key(f, ab);
    points.push_back(p.project(key));
    p.query(key, out);
    weights.emplace_back(p.last_weights().begin(), p.last_weights().end());
  }
  const std::vector<int> face = delaunay_2d_locate_reference(p.triangulation(), points);
  int inside = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (face[i] < 0) {
      CHECK(nonzero(weights[i]) <= 2);  // CGAL says infinite face: we used the hull
      continue;
    }
    ++inside;
    // Inside: the weights sit on the vertices of CGAL's face (or a subset on an edge).
    for (size_t s = 0; s < weights[i].size(); ++s) {
      if (weights[i][s] < 1e-9) continue;
      const auto& t = p.triangulation().triangles[face[i]];
      CHECK((t[0] == static_cast<int>(s) || t[1] == static_cast<int>(s) || t[2] == static_cast<int>(s)));
    }
  }
  CHECK(inside > 10);
}

TEST_CASE("delaunay pose space: degenerate sample sets", "[pose_space_delaunay]") {
  PoseSpaceFixture f = make_pose_space_fixture(15, 3, 3, 9);
  PoseSpaceSamples all = fixture_samples(f);
  std::vector<Eigen::Quaterniond> out(15);
  SECTION("one sample: it everywhere") {
    PoseSpaceSamples one = all;
    one.keys.resize(1);
    one.values.resize(1);
    PoseSpaceDelaunay p;
    REQUIRE(p.build(one).ok());
    p.query(fixture_key(f, {0.9, -0.9}), out);
    for (int j = 0; j < 15; ++j)
      if (one.fill[j]) CHECK(quat_angle(out[j], one.values[0][j]) < 1e-12);
  }
  SECTION("two samples: interpolation along the segment") {
    PoseSpaceSamples two = all;
    two.keys.resize(2);
    two.values.resize(2);
    PoseSpaceDelaunay p;
    REQUIRE(p.build(two).ok());
    CHECK(p.triangulation().dimension == 1);
    // Halfway between the two keys (slerp per joint) projects to the segment's middle region.
    std::vector<Eigen::Quaterniond> mid;
    for (size_t k = 0; k < two.keys[0].size(); ++k) mid.push_back(two.keys[0][k].slerp(0.5, two.keys[1][k]));
    p.query(mid, out);
    CHECK(p.last_weights()[0] > 0.2);
    CHECK(p.last_weights()[1] > 0.2);
    p.query(two.keys[1], out);
    CHECK(p.last_weights()[1] == Approx(1.0));
  }
  SECTION("repeated key: collinear fallback keeps the first") {
    PoseSpaceSamples rep = all;
    rep.keys[2] = rep.keys[0];
    PoseSpaceDelaunay p;
    REQUIRE(p.build(rep).ok());
    CHECK(p.triangulation().dimension == 1);
    CHECK(p.triangulation().duplicates == std::vector<int>{2});
  }
  SECTION("no controlled joint: the samples are averaged") {
    PoseSpaceSamples none = all;
    none.controlled.clear();
    for (auto& k : none.keys) k.clear();
    PoseSpaceDelaunay p;
    REQUIRE(p.build(none).ok());
    p.query({}, out);
    for (double w : p.last_weights()) CHECK(w == Approx(1.0 / 3.0));
  }
}
