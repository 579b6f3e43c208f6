#include "core/pose_space/pose_space_evaluation.h"

#include "pose_space_fixture.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::make_pose_space_fixture;

TEST_CASE("parse_eval_method", "[pose_space_evaluation]") {
  CHECK_FALSE(parse_eval_method("nope").ok());
  CHECK_FALSE(parse_eval_method("rbf:guess").ok());
  CHECK_FALSE(parse_eval_method("rbf:refit:some").ok());
  CHECK_FALSE(parse_eval_method("rbf:refit:all:x").ok());
  const Result<PoseSpaceEvalMethod> m = parse_eval_method("delaunay:sample:leaves");
  REQUIRE(m.ok());
  CHECK(m->interpolator == "delaunay");
  CHECK(m->data.values == PoseSpaceValues::kSample);
  CHECK(m->data.fill == PoseSpaceFill::kLeaves);
  const Result<PoseSpaceEvalMethod> d = parse_eval_method("rbf");
  REQUIRE(d.ok());
  CHECK(d->data.values == PoseSpaceSampleOptions{}.values);
  CHECK(d->data.fill == PoseSpaceSampleOptions{}.fill);
}

TEST_CASE("evaluate_pose_space rejects what it cannot measure", "[pose_space_evaluation]") {
  auto f = make_pose_space_fixture(20, 3, 8);
  PoseSpaceEvalOptions o;
  o.methods = {"rigid", "nope"};
  const Result<PoseSpaceEvalReport> r = evaluate_pose_space(f.plan, f.rig, o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("nope") != std::string::npos);

  auto one = make_pose_space_fixture(20, 3, 1);
  CHECK_FALSE(evaluate_pose_space(one.plan, one.rig).ok());

  f.plan.samples[3].time += 0.05;  // no rig sample at that time
  const Result<PoseSpaceEvalReport> r2 = evaluate_pose_space(f.plan, f.rig);
  REQUIRE_FALSE(r2.ok());
  CHECK(r2.error().find("samples/3") != std::string::npos);
}

TEST_CASE("evaluate_pose_space: interpolation beats rigid on a smooth pose family",
          "[pose_space_evaluation][release]") {
  const auto f = make_pose_space_fixture(40, 5, 30, 21);
  const Result<PoseSpaceEvalReport> r = evaluate_pose_space(f.plan, f.rig);
  REQUIRE(r.ok());
  REQUIRE(r->methods == default_eval_methods());
  REQUIRE(r->samples.size() == 30);
  CHECK(r->controlled == 5);
  CHECK(r->filled_deforming > 5);
  CHECK(r->filled_deforming < 35);
  // Rigid is what the plan reached: its error is the plan's own (here the fixture stores 0 while the
  // driven bones are exact and the rest rigid, so it is simply the rigid error).
  const size_t rigid = 0;
  REQUIRE(r->methods[rigid] == "rigid");
  for (size_t m = 1; m < r->methods.size(); ++m) {
    INFO(r->methods[m] << " " << r->total[m] << " vs rigid " << r->total[rigid]);
    if (r->methods[m].find(":leaves") != std::string::npos) {
      // Bones between device joints stay rigid, and the detail bones hang off them: a smaller gain.
      CHECK(r->total_filled[m] < r->total_filled[rigid]);
      CHECK(r->total[m] < r->total[rigid]);
    } else {
      CHECK(r->total[m] < 0.5 * r->total[rigid]);
      CHECK(r->total_filled[m] < 0.5 * r->total_filled[rigid]);
    }
  }
  for (const PoseSpaceEvalSample& s : r->samples) {
    REQUIRE(s.rotations.size() == r->methods.size());
    for (size_t m = 0; m < r->methods.size(); ++m) {
      CHECK(s.error[m] >= 0.0);
      // The device's rotations are kept on the controlled joints.
      for (int d : f.driven)
        CHECK(quat_angle(s.rotations[m][d], f.plan.samples[s.plan_sample].local_rotations[d]) < 1e-9);
    }
  }
}
