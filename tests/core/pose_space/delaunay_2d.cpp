#include "core/pose_space/delaunay_2d.h"

#include <cmath>
#include <random>

#include "test_support.h"
#include "random_draws.h"

using namespace tangible;

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool contains(const Delaunay2d& d, int t, const Eigen::Vector2d& p) {
  const auto& tri = d.triangles[t];
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d a = d.points[tri[k]], b = d.points[tri[(k + 1) % 3]];
    if (cross(b - a, p - a) < -1e-12) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("delaunay_2d rejects empty and non-finite input", "[delaunay_2d]") {
  CHECK_FALSE(delaunay_2d({}).ok());
  const Result<Delaunay2d> r = delaunay_2d({{0, 0}, {1, NAN}, {0, 1}});
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("point 1") != std::string::npos);
  CHECK_FALSE(delaunay_2d({{INFINITY, 0}}).ok());
}

TEST_CASE("delaunay_2d degenerate sets", "[delaunay_2d]") {
  SECTION("one point") {
    const Result<Delaunay2d> r = delaunay_2d({{1, 2}});
    REQUIRE(r.ok());
    CHECK(r->dimension == 0);
    CHECK(r->triangles.empty());
    CHECK(r->hull.empty());
  }
  SECTION("coincident points are reported as duplicates") {
    const Result<Delaunay2d> r = delaunay_2d({{1, 2}, {1, 2}, {1, 2}});
    REQUIRE(r.ok());
    CHECK(r->dimension == 0);
    CHECK(r->duplicates == std::vector<int>{1, 2});
  }
  SECTION("collinear points become segments in order along the line") {
    const Result<Delaunay2d> r = delaunay_2d({{2, 2}, {0, 0}, {3, 3}, {1, 1}, {1, 1}});
    REQUIRE(r.ok());
    CHECK(r->dimension == 1);
    CHECK(r->triangles.empty());
    CHECK(r->duplicates == std::vector<int>{4});
    REQUIRE(r->hull.size() == 3);
    // Either direction along the line is fine, but consecutive and covering all distinct points.
    const std::vector<int> order = {r->hull[0][0], r->hull[0][1], r->hull[1][1], r->hull[2][1]};
    const bool forward = order == std::vector<int>{1, 3, 0, 2};
    const bool backward = order == std::vector<int>{2, 0, 3, 1};
    CHECK((forward || backward));
    CHECK(r->hull[0][1] == r->hull[1][0]);
    CHECK(r->hull[1][1] == r->hull[2][0]);
  }
}

TEST_CASE("delaunay_2d square with a centre", "[delaunay_2d]") {
  const Result<Delaunay2d> r = delaunay_2d({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}});
  REQUIRE(r.ok());
  CHECK(r->dimension == 2);
  CHECK(r->triangles.size() == 4);
  CHECK(r->hull.size() == 4);
  for (const auto& t : r->triangles) {
    CHECK(cross(r->points[t[1]] - r->points[t[0]], r->points[t[2]] - r->points[t[0]]) > 0);  // CCW
    CHECK((t[0] == 4 || t[1] == 4 || t[2] == 4));  // every triangle uses the centre
  }
  for (const auto& e : r->hull)  // inside on the left
    CHECK(cross(r->points[e[1]] - r->points[e[0]], Eigen::Vector2d(0.5, 0.5) - r->points[e[0]]) > 0);
}

TEST_CASE("delaunay_2d random points: empty circumcircles, CGAL location agrees", "[delaunay_2d]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector2d d = test::draw_vector2(u, rng);
    pts.emplace_back(d.x(), 0.3 * d.y());
  }
  const Result<Delaunay2d> r = delaunay_2d(pts);
  REQUIRE(r.ok());
  REQUIRE(r->dimension == 2);
  // Euler: T = 2P - 2 - H for points in general position.
  CHECK(static_cast<int>(r->triangles.size()) == 2 * 60 - 2 - static_cast<int>(r->hull.size()));
  for (const auto& t : r->triangles) {
    const Eigen::Vector2d a = pts[t[0]], b = pts[t[1]], c = pts[t[2]];
    // Circumcentre.
    const double d = 2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
    const Eigen::Vector2d o((a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) +
                             c.squaredNorm() * (a.y() - b.y())) /
                                d,
                            (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) +
                             c.squaredNorm() * (b.x() - a.x())) /
                                d);
    const double r2 = (a - o).squaredNorm();
    for (int i = 0; i < 60; ++i)
      if (i != t[0] && i != t[1] && i != t[2]) CHECK((pts[i] - o).squaredNorm() >= r2 * (1 - 1e-9));
  }
  std::vector<Eigen::Vector2d> queries;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d d = test::draw_vector2(u, rng);
    queries.emplace_back(1.3 * d.x(), 0.5 * d.y());
  }
  const std::vector<int> found = delaunay_2d_locate_reference(*r, queries);
  REQUIRE(found.size() == queries.size());
  int outside = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    if (found[i] < 0) {
      ++outside;
      for (size_t t = 0; t < r->triangles.size(); ++t)
        CHECK_FALSE(contains(*r, static_cast<int>(t), queries[i]));
    } else {
      CHECK(contains(*r, found[i], queries[i]));
    }
  }
  CHECK(outside > 0);  // the query box is larger than the hull: infinite faces were met
  CHECK(outside < 200);
}
