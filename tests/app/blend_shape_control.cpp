// The window's blend-shape weights (app/gui/blend_shape_control.h), without a window: invalid mappings and
// projects first, then the order of the stages (the pose's own weights, the mapping, pinned channels), the
// sources read off the pose, and the proposal that replaces one source's rows.
#include "app/gui/blend_shape_control.h"

#include <cmath>
#include <numbers>

#include "core/rig/morphing.h"
#include "io/gltf_morph_rig.h"
#include "test_support.h"

using namespace tangible;
using tangible::app::BlendShapeControl;

namespace {

constexpr double kBlendDeg = std::numbers::pi / 180.0;

Pose blend_bind_pose(const Rig& rig) {
  Pose p;
  p.local = rig.skeleton.bind_local;
  return p;
}

}  // namespace

TEST_CASE("blend shapes in the window: a bad mapping is refused with the project's name, nothing applied",
          "[app][morph]") {
  const Rig rig = test::make_morph_rig();  // 5 channels: Head 3, Tail 2
  REQUIRE(rig.mesh.morph_channel_count() == 5);
  BlendShapeControl bs;
  bs.reset(&rig);
  MorphMapping bad;
  bad.sources = {{MorphSourceKind::kSlider, 0}};
  bad.rows = {{0, MorphAngle::kBendA, 7, 0.0, 1.0}};
  auto s = bs.restore(rig, nullptr, bad, "face.tangible.json");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("face.tangible.json: morph mapping: rows[0].channel"));
  CHECK(bs.mapping.rows.empty());
  bad.sources = {{MorphSourceKind::kPoseJoint, 2}};  // the rig has joints 0 and 1
  bad.rows = {{0, MorphAngle::kBendA, 0, 0.0, 1.0}};
  s = bs.restore(rig, nullptr, bad, "face.tangible.json");
  REQUIRE_FALSE(s.ok());
  CHECK_THAT(s.error(), Catch::Contains("sources[0].index: the character has no joint 2"));
  // An edit that breaks the table is reported and not applied (the weights stay the pose's).
  bs.mapping = bad;
  bs.mapping.sources[0].index = 1;
  bs.mapping.rows[0].angle_one = bs.mapping.rows[0].angle_zero;
  bs.mapping_changed();
  CHECK(bs.unsaved);
  CHECK_THAT(bs.mapping_error(), Catch::Contains("rows[0]"));
  Pose p = blend_bind_pose(rig);
  bs.apply(rig, nullptr, p);
  CHECK(p.weights == default_morph_weights(rig.mesh.morphs));
  // A rig without blend shapes gets no weights.
  Rig plain = rig;
  plain.mesh.morphs.clear();
  BlendShapeControl none;
  none.reset(&plain);
  Pose q = blend_bind_pose(plain);
  q.weights = {0.5f};
  none.apply(plain, nullptr, q);
  CHECK(q.weights.empty());
  CHECK(none.shown().empty());
  CHECK_FALSE(app::morph_only(plain));
}

TEST_CASE("blend shapes in the window: clip weights, then the mapping, then pinned sliders", "[app][morph]") {
  const Rig rig = test::make_morph_rig();
  BlendShapeControl bs;
  bs.reset(&rig);
  CHECK(app::morph_channel_name(rig.mesh, 1) == "Frown");
  CHECK(app::morph_channel_name(rig.mesh, 3) == rig.mesh.morphs[1].targets[0].name);
  CHECK(app::morph_channel_name(rig.mesh, 5).empty());

  // Stage 1: a pose without weights shows the defaults; a clip's weights pass through.
  Pose p = blend_bind_pose(rig);
  bs.apply(rig, nullptr, p);
  CHECK(p.weights == default_morph_weights(rig.mesh.morphs));
  std::vector<float> clip_weights;
  sample_clip_weights(rig.mesh.morphs, rig.clips[0], 0.5 * rig.clips[0].duration, clip_weights);
  p = blend_bind_pose(rig);
  p.weights = clip_weights;
  bs.apply(rig, nullptr, p);
  CHECK(p.weights == clip_weights);

  // Stage 2: slider 0's bend a drives channel 0 from 0 to 45 degrees; the neck's bend a (a pose joint)
  // drives channel 3 the other way; undriven channels keep the clip's weights.
  bs.mapping.sources = {{MorphSourceKind::kSlider, 0}, {MorphSourceKind::kPoseJoint, 1}};
  bs.mapping.rows = {{0, MorphAngle::kBendA, 0, 0.0, 45 * kBlendDeg}, {1, MorphAngle::kBendA, 3, 0.0, -30 * kBlendDeg}};
  bs.mapping_changed();
  CHECK(bs.mapping_error().empty());
  bs.slider(0).bend_a = 22.5 * kBlendDeg;
  p = blend_bind_pose(rig);
  p.weights = clip_weights;
  p.local[1].rotation = rig.skeleton.bind_local[1].rotation * Eigen::AngleAxisd(-15 * kBlendDeg, Eigen::Vector3d::UnitZ());
  bs.apply(rig, nullptr, p);
  CHECK(p.weights[0] == Approx(0.5).margin(1e-6));
  CHECK(p.weights[3] == Approx(0.5).margin(1e-6));
  for (int c : {1, 2, 4}) CHECK(p.weights[c] == clip_weights[c]);
  REQUIRE(bs.source_angles().size() == 2);
  CHECK(bs.source_angles()[1].bend_a == Approx(-15 * kBlendDeg).margin(1e-9));
  // Clamped to [0, 1].
  bs.slider(0).bend_a = 90 * kBlendDeg;
  bs.apply(rig, nullptr, p);
  CHECK(p.weights[0] == 1.0f);

  // Stage 3: a pinned channel holds its slider's weight over the clip and the mapping, until released.
  bs.pin(0, 0.25f);
  bs.pin(2, 3.0f);  // clamped
  bs.pin(9, 1.0f);  // no such channel: ignored
  CHECK(bs.pinned_count() == 2);
  bs.apply(rig, nullptr, p);
  CHECK(p.weights[0] == 0.25f);
  CHECK(p.weights[2] == 1.0f);
  CHECK(bs.shown() == p.weights);
  bs.release(0);
  bs.apply(rig, nullptr, p);
  CHECK(p.weights[0] == 1.0f);
  bs.release_all();
  CHECK(bs.pinned_count() == 0);

  // A new character starts clean.
  bs.reset(&rig);
  CHECK(bs.mapping.rows.empty());
  CHECK_FALSE(bs.unsaved);
}

TEST_CASE("blend shapes in the window: Propose replaces one source's rows and keeps the others",
          "[app][morph]") {
  const Rig rig = test::make_morph_rig();
  BlendShapeControl bs;
  bs.reset(&rig);
  bs.mapping.sources = {{MorphSourceKind::kSlider, 3}};
  bs.mapping.rows = {{0, MorphAngle::kTwist, 4, 0.0, 1.0}};
  // A slider has nothing in the pose to fit: the paper's layout on it (bend a V / ^, twist, bend b), which
  // replaces the slider's own row.
  REQUIRE(bs.propose(rig, {MorphSourceKind::kSlider, 3}, MorphFitJoint{}).ok());
  REQUIRE(bs.last_fit().has_value());
  CHECK_FALSE(bs.last_fit()->fitted);
  CHECK(bs.mapping.sources.size() == 1);
  CHECK(bs.mapping.rows == default_morph_mapping(5, {MorphSourceKind::kSlider, 3}).rows);
  CHECK(bs.unsaved);
  // The neck's proposal from the clips joins as a second source; the slider's rows stay.
  const size_t slider_rows = bs.mapping.rows.size();
  REQUIRE(bs.propose(rig, {MorphSourceKind::kPoseJoint, 1}, morph_fit_joint_of_skeleton(rig.skeleton, 1)).ok());
  REQUIRE(bs.mapping.sources.size() == 2);
  CHECK(bs.mapping.sources[1] == MorphSource{MorphSourceKind::kPoseJoint, 1});
  size_t on_slider = 0, on_neck = 0;
  for (const MorphMappingRow& r : bs.mapping.rows) (r.source == 0 ? on_slider : on_neck) += 1;
  CHECK(on_slider == slider_rows);
  CHECK(on_neck >= 1);
  CHECK(bs.mapping_error().empty());
  // Proposing the neck again replaces its rows (same count), not adds to them.
  REQUIRE(bs.propose(rig, {MorphSourceKind::kPoseJoint, 1}, morph_fit_joint_of_skeleton(rig.skeleton, 1)).ok());
  CHECK(bs.mapping.rows.size() == slider_rows + on_neck);
  // Removing a source drops its rows and renumbers the later ones.
  app::remove_morph_source(bs.mapping, 0);
  CHECK(bs.mapping.sources.size() == 1);
  CHECK(bs.mapping.rows.size() == on_neck);
  for (const MorphMappingRow& r : bs.mapping.rows) CHECK(r.source == 0);
}

TEST_CASE("blend shapes in the window: a new plan without the mapping's joint part is named, not read",
          "[app][morph]") {
  const Rig rig = test::make_morph_rig();
  BlendShapeControl bs;
  bs.reset(&rig);
  Plan plan;
  PlanPart joint;
  joint.kind = PartKind::kJoint;
  joint.joint = 1;
  joint.label = "J1";
  plan.parts = {joint};
  bs.mapping.sources = {{MorphSourceKind::kPlanJoint, 0}};
  bs.mapping.rows = {{0, MorphAngle::kBendA, 0, 0.0, 45 * kBlendDeg}};
  bs.plan_changed(&plan);
  CHECK(bs.mapping_error().empty());
  CHECK_FALSE(bs.unsaved);  // a check, not an edit
  bs.mapping.sources[0].index = 3;
  bs.plan_changed(&plan);
  CHECK_THAT(bs.mapping_error(), Catch::Contains("sources[0].index: the plan has no part 3"));
  Pose p = blend_bind_pose(rig);
  bs.apply(rig, &plan, p);
  CHECK(p.weights == default_morph_weights(rig.mesh.morphs));
}
