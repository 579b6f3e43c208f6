// Behaviour every pose interpolator shares (core/pose_space/pose_interpolator.h), checked for each method.
#include <algorithm>
#include <numbers>

#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_choice.h"
#include "pose_space_helpers.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::fixture_key;
using tangible::test::fixture_samples;
using tangible::test::make_pose_space_fixture;
using tangible::test::PoseSpaceFixture;

namespace {

double max_angle(const std::vector<Eigen::Quaterniond>& a, const std::vector<Eigen::Quaterniond>& b) {
  double m = 0;
  for (size_t j = 0; j < a.size(); ++j) m = std::max(m, quat_angle(a[j], b[j]));
  return m;
}

// Largest joint-rotation jump between consecutive steps along a closed loop in parameter space.
double max_jump(const PoseInterpolator& interp, const PoseSpaceFixture& f, int steps) {
  const int J = f.rig.skeleton.joint_count();
  std::vector<Eigen::Quaterniond> prev(J), cur(J);
  double jump = 0;
  for (int i = 0; i <= steps; ++i) {
    const double t = 2 * std::numbers::pi * i / steps;
    // A loop that leaves the samples' hull (radius 1.3 > the samples' box) and comes back inside.
    const Eigen::Vector2d ab(1.3 * std::cos(t), 0.9 * std::sin(2 * t));
    interp.query(fixture_key(f, ab), cur);
    if (i > 0) jump = std::max(jump, max_angle(prev, cur));
    std::swap(prev, cur);
  }
  return jump;
}

}  // namespace

TEST_CASE("pose interpolators: factory names", "[pose_interpolator]") {
  CHECK(make_pose_interpolator("nope") == nullptr);
  CHECK(make_pose_interpolator("rbf-smooth-") == nullptr);
  CHECK(make_pose_interpolator("rbf-smooth-x") == nullptr);
  CHECK(make_pose_interpolator("rbf-smooth--1") == nullptr);
  REQUIRE(make_pose_interpolator("rbf-smooth-0.5"));
  CHECK(make_pose_interpolator("rbf-smooth-0.5")->name() == "rbf-smooth-0.5");
  for (const std::string& m : pose_interpolator_methods()) {
    auto p = make_pose_interpolator(m);
    REQUIRE(p);
    CHECK(p->name() == m);
  }
  CHECK(make_pose_interpolator(default_pose_interpolator()) != nullptr);
  CHECK(default_pose_interpolator() == "auto");
  // The paper's method stays available by name.
  CHECK(make_pose_interpolator("delaunay") != nullptr);
}

TEST_CASE("pose interpolators reject invalid samples", "[pose_interpolator]") {
  const PoseSpaceFixture f = make_pose_space_fixture(12, 3, 5);
  const PoseSpaceSamples good = fixture_samples(f);
  REQUIRE(validate(good).ok());
  std::vector<std::pair<std::string, PoseSpaceSamples>> bad;
  {
    PoseSpaceSamples s = good;
    s.rest.pop_back();
    bad.emplace_back("rest size", s);
  }
  {
    PoseSpaceSamples s = good;
    s.controlled[1] = 12;
    bad.emplace_back("controlled out of range", s);
  }
  {
    PoseSpaceSamples s = good;
    s.controlled[1] = s.controlled[0];
    bad.emplace_back("controlled twice", s);
  }
  {
    PoseSpaceSamples s = good;
    s.keys[2].pop_back();
    bad.emplace_back("key size", s);
  }
  {
    PoseSpaceSamples s = good;
    s.values.pop_back();
    bad.emplace_back("values count", s);
  }
  {
    PoseSpaceSamples s = good;
    s.values[3][4] = Eigen::Quaterniond(NAN, 0, 0, 1);
    bad.emplace_back("nan value", s);
  }
  {
    PoseSpaceSamples s = good;
    s.keys[0][0] = Eigen::Quaterniond(0, 0, 0, 0);
    bad.emplace_back("zero key", s);
  }
  for (const auto& [what, s] : bad) {
    INFO(what);
    CHECK_FALSE(validate(s).ok());
    for (const std::string& m : pose_interpolator_methods())
      CHECK_FALSE(make_pose_interpolator(m)->build(s).ok());
  }
  const Status st = validate(bad[3].second);
  CHECK(st.error().find("sample 2") != std::string::npos);
}

TEST_CASE("pose interpolators with no samples give the rest rotations", "[pose_interpolator]") {
  const PoseSpaceFixture f = make_pose_space_fixture(12, 3, 0);
  const PoseSpaceSamples s = fixture_samples(f);
  const std::vector<Eigen::Quaterniond> key = fixture_key(f, {0.3, -0.2});
  for (const std::string& m : pose_interpolator_methods()) {
    INFO(m);
    auto p = make_pose_interpolator(m);
    REQUIRE(p->build(s).ok());
    std::vector<Eigen::Quaterniond> out(12);
    p->query(key, out);
    for (int j = 0; j < 12; ++j) {
      const auto it = std::find(f.driven.begin(), f.driven.end(), j);
      if (it != f.driven.end())
        CHECK(out[j].coeffs() == key[it - f.driven.begin()].coeffs());
      else
        CHECK(quat_angle(out[j], f.rig.skeleton.bind_local[j].rotation) < 1e-12);
    }
  }
}

TEST_CASE("pose interpolators reproduce every sample at its own device pose", "[pose_interpolator]") {
  const PoseSpaceFixture f = make_pose_space_fixture(40, 5, 25, 3);
  const PoseSpaceSamples given = fixture_samples(f);
  for (const std::string& m : pose_interpolator_methods()) {
    // rigid does not interpolate; the smoothing RBF states its residual (pose_space_choice tests).
    if (m == "rigid" || pose_interpolator_smooths(m)) continue;
    INFO(m);
    auto p = make_pose_interpolator(m);
    REQUIRE(p->build(given).ok());
    // "auto" reproduces the values it chose to give its interpolator: to rounding when it chose an
    // interpolating method, else within the residual it states (issue 17: the leave-one-out may prefer a
    // regularised RBF), which must be the residual measured here.
    const PoseSpaceChoice* chosen = pose_space_choice_of(*p);
    const PoseSpaceSamples& s = chosen ? chosen->data : given;
    const bool smoothing = chosen && chosen->smoothing;
    if (chosen) {
      INFO("auto chose " << chosen->label << ", stated residual " << chosen->sample_residual);
      CHECK(chosen->smoothing == pose_interpolator_smooths(chosen->method));
      if (!smoothing) CHECK(chosen->sample_residual < 1e-6);
    }
    const double tolerance = smoothing ? chosen->sample_residual + 1e-12 : 1e-6;
    double residual = 0;  // largest angle over filled joints and samples
    std::vector<Eigen::Quaterniond> out(40);
    for (int i = 0; i < s.sample_count(); ++i) {
      p->query(s.keys[i], out);
      // Filled joints reproduce the sample, the others keep the device's or the rest rotations.
      int filled = 0;
      for (int j = 0; j < 40; ++j) {
        const auto it = std::find(s.controlled.begin(), s.controlled.end(), j);
        if (it != s.controlled.end())
          CHECK(out[j].coeffs() == s.keys[i][it - s.controlled.begin()].coeffs());
        else if (s.fill[j]) {
          const double angle = quat_angle(out[j], s.values[i][j]);
          CHECK(angle < tolerance);
          residual = std::max(residual, angle);
          ++filled;
        } else
          CHECK(quat_angle(out[j], s.rest[j]) < 1e-12);
      }
      CHECK(filled > 5);
      double sum = 0;
      for (double w : p->last_weights()) sum += w;
      CHECK(sum == Approx(1.0).margin(1e-9));
    }
    if (chosen) CHECK(residual == Approx(chosen->sample_residual).margin(1e-12));
  }
}

TEST_CASE("pose interpolators keep the controlled joints at the device's rotations", "[pose_interpolator]") {
  const PoseSpaceFixture f = make_pose_space_fixture(40, 5, 25, 4);
  const PoseSpaceSamples s = fixture_samples(f);
  for (const std::string& m : pose_interpolator_methods()) {
    INFO(m);
    auto p = make_pose_interpolator(m);
    REQUIRE(p->build(s).ok());
    std::vector<Eigen::Quaterniond> out(40);
    for (const Eigen::Vector2d& ab :
         {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(3.0, -2.0), Eigen::Vector2d(-0.7, 0.9)}) {
      const auto key = fixture_key(f, ab);
      p->query(key, out);
      for (size_t k = 0; k < f.driven.size(); ++k) CHECK(out[f.driven[k]].coeffs() == key[k].coeffs());
      for (const auto& q : out) CHECK(q.norm() == Approx(1.0).margin(1e-12));
    }
  }
}

TEST_CASE("pose interpolators are continuous along a path", "[pose_interpolator][release]") {
  const PoseSpaceFixture f = make_pose_space_fixture(40, 5, 25, 5);
  // The method's own continuity, on the fixture's smooth sample rotations (every joint filled).
  const PoseSpaceSamples s = fixture_samples(f, {PoseSpaceValues::kSample, PoseSpaceFill::kAll});
  for (const std::string& m : pose_interpolator_methods()) {
    INFO(m);
    auto p = make_pose_interpolator(m);
    REQUIRE(p->build(s).ok());
    // Continuous (indeed Lipschitz): refining the path 8x shrinks the largest jump about 8x; a jump
    // in the output would stay the same size however fine the steps.
    const double coarse = max_jump(*p, f, 2000);
    const double fine = max_jump(*p, f, 16000);
    INFO("coarse " << coarse << " fine " << fine);
    CHECK(coarse < 0.05);
    CHECK(fine < 0.25 * coarse + 1e-9);
  }
}

TEST_CASE("pose interpolators are continuous on the default (refit) sample data",
          "[pose_interpolator][release]") {
  // Refit values can change steeply between samples (they compensate for rigid bones), so only the
  // shrinking of the largest jump is required here, not a small absolute bound.
  const PoseSpaceFixture f = make_pose_space_fixture(40, 5, 25, 5);
  const PoseSpaceSamples s = fixture_samples(f);
  for (const std::string& m : pose_interpolator_methods()) {
    INFO(m);
    auto p = make_pose_interpolator(m);
    REQUIRE(p->build(s).ok());
    const double coarse = max_jump(*p, f, 2000);
    const double fine = max_jump(*p, f, 16000);
    INFO("coarse " << coarse << " fine " << fine);
    CHECK(fine < 0.5 * coarse + 1e-9);
  }
}
