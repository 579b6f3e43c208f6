// The per-character choice of a pose-space configuration (core/pose_space/pose_space_choice.h).
#include "core/pose_space/pose_space_choice.h"

#include <cmath>

#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_evaluation.h"
#include "core/pose_space/pose_space_measure.h"
#include "pose_space_helpers.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::fixture_samples;
using tangible::test::make_pose_space_fixture;

TEST_CASE("choose_pose_space rejects what it cannot measure", "[pose_space_choice]") {
  const PoseSpaceSamples good = fixture_samples(make_pose_space_fixture(20, 3, 8));
  REQUIRE(good.measure);
  PoseSpaceSamples s = good;
  s.measure_index.pop_back();
  CHECK_FALSE(choose_pose_space(s).ok());
  s = good;
  s.measure_index[2] = 99;
  CHECK_FALSE(choose_pose_space(s).ok());
  PoseSpaceChoiceOptions o;
  o.interpolators = {"rbf", "nope"};
  const Result<PoseSpaceChoice> bad = choose_pose_space(good, o);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().find("nope") != std::string::npos);
  o.interpolators = {"auto"};
  CHECK_FALSE(choose_pose_space(good, o).ok());
}

TEST_CASE("choose_pose_space without measuring data keeps the given values", "[pose_space_choice]") {
  PoseSpaceSamples s = fixture_samples(make_pose_space_fixture(20, 3, 8));
  s.measure = nullptr;
  s.measure_index.clear();
  const Result<PoseSpaceChoice> c = choose_pose_space(s);
  REQUIRE(c.ok());
  CHECK_FALSE(c->measured);
  CHECK(c->method == "rbf");
  CHECK(c->data.values == s.values);
  CHECK(c->sample_residual < 1e-6);
}

TEST_CASE("choose_pose_space never reads the samples it is not given (nesting)", "[pose_space_choice]") {
  const PoseSpaceSamples all = fixture_samples(make_pose_space_fixture(24, 3, 14, 7));
  const int held_out = 5;
  const PoseSpaceSamples others = without_sample(all, held_out);
  CHECK(others.measure_index.size() == 13);
  // The same subset over measuring data whose held-out sample is garbage: the same choice, bit for bit.
  auto broken = std::make_shared<PoseSpaceMeasure>(*all.measure);
  for (Eigen::Matrix4d& m : broken->truth[held_out]) m.setConstant(1e3);
  for (PoseSpaceValueSource& v : broken->sources)
    for (Eigen::Quaterniond& q : v.values[held_out]) q = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  PoseSpaceSamples others_broken = others;
  others_broken.measure = broken;
  const Result<PoseSpaceChoice> a = choose_pose_space(others), b = choose_pose_space(others_broken);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->measured);
  CHECK(a->label == b->label);
  CHECK(a->loo_error == b->loo_error);
  CHECK(a->joint_source == b->joint_source);
  // ...while the choice from all samples sees it.
  PoseSpaceSamples all_broken = all;
  all_broken.measure = broken;
  const Result<PoseSpaceChoice> c = choose_pose_space(all), d = choose_pose_space(all_broken);
  REQUIRE(c.ok());
  REQUIRE(d.ok());
  CHECK(c->loo_error != d->loo_error);
}

TEST_CASE("choose_pose_space scores a configuration as interp-eval measures it", "[pose_space_choice]") {
  const auto f = make_pose_space_fixture(30, 4, 16, 9);
  PoseSpaceEvalOptions eo;
  eo.methods = {"rbf:refit:leaves", "idw:refit:all"};
  const Result<PoseSpaceEvalReport> r = evaluate_pose_space(f.plan, f.rig, eo);
  REQUIRE(r.ok());
  PoseSpaceChoiceOptions o;
  o.interpolators = {"rbf", "idw"};
  o.per_joint = false;
  const Result<PoseSpaceChoice> c = choose_pose_space(fixture_samples(f), o);
  REQUIRE(c.ok());
  for (size_t m = 0; m < eo.methods.size(); ++m) {
    bool found = false;
    for (const PoseSpaceCandidateError& k : c->candidates)
      if (k.label == eo.methods[m]) {
        found = true;
        INFO(k.label);
        CHECK(k.loo_error == Approx(r->total[m]).epsilon(1e-6));
      }
    CHECK(found);
  }
  // The choice is the best whole configuration it scored.
  for (const PoseSpaceCandidateError& k : c->candidates) CHECK(c->loo_error <= k.loo_error);
}

TEST_CASE(
    "choose_pose_space: interpolating choices pass through the samples, smoothing ones state a residual",
    "[pose_space_choice]") {
  const PoseSpaceSamples s = fixture_samples(make_pose_space_fixture(30, 4, 16, 11));
  PoseSpaceChoiceOptions o;
  o.interpolators = {"rbf"};
  const Result<PoseSpaceChoice> exact = choose_pose_space(s, o);
  REQUIRE(exact.ok());
  CHECK(exact->sample_residual < 1e-6);
  o.interpolators = {"rbf-smooth-0.1"};
  const Result<PoseSpaceChoice> smooth = choose_pose_space(s, o);
  REQUIRE(smooth.ok());
  CHECK(smooth->sample_residual > 1e-4);
  // The auto interpolator is that choice.
  auto a = make_pose_interpolator("auto");
  REQUIRE(a->build(s).ok());
  const PoseSpaceChoice* chosen = pose_space_choice_of(*a);
  REQUIRE(chosen);
  CHECK(chosen->measured);
  CHECK(pose_space_choice_of(*make_pose_interpolator("rbf")) == nullptr);
}
