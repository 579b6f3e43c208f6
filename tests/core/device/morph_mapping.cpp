// core/device/morph_mapping: joint angles -> morph weights (rows that add up, clamped), the paper's default,
// and the clamped least-squares proposal from sample poses. Invalid cases first.
#include "core/device/morph_mapping.h"

#include <cmath>
#include <numbers>
#include <random>

#include "core/rig/morphing.h"
#include "core/rig/sample_poses.h"
#include "plan_fixtures.h"
#include "test_support.h"

using namespace tangible;

namespace {

constexpr double kMmDeg = std::numbers::pi / 180.0;

MorphMappingRow mm_row(int source, MorphAngle angle, int channel, double zero_deg, double one_deg) {
  return {source, angle, channel, zero_deg * kMmDeg, one_deg * kMmDeg};
}

// A known clamped-linear law: channel c = clamp(c0 + g_twist * (t1 + t2) + g_a * bend_a + g_b * bend_b).
struct MmLaw {
  double constant, twist, bend_a, bend_b;
  double linear(const JointAngles& a) const {
    return constant + twist * (a.twist1 + a.twist2) + bend_a * a.bend_a + bend_b * a.bend_b;
  }
  double weight(const JointAngles& a) const { return std::clamp(linear(a), 0.0, 1.0); }
};

// Channel 3 never moves (flat: left undriven); the others each mix one to three angles.
const std::vector<MmLaw>& mm_laws() {
  static const std::vector<MmLaw> laws = {{0.1, 0.0, 1.2, 0.0},
                                          {-0.2, 0.4, -1.5, 0.0},
                                          {0.3, 0.9, 0.0, -0.5},
                                          {0.0, 0.0, 0.0, 0.0},
                                          {0.5, 0.0, 0.0, 2.0}};
  return laws;
}

// The linear part that a fitted mapping's rows of `channel` add up to (before the clamp), in double.
double mm_row_sum(const MorphMapping& m, int channel, const JointAngles& a) {
  double sum = 0.0;
  for (const MorphMappingRow& r : m.rows)
    if (r.channel == channel) sum += (morph_angle_value(a, r.angle) - r.angle_zero) / (r.angle_one - r.angle_zero);
  return sum;
}

// A two-joint rig (root, head) with one morph group of `channels` targets; the head's bind rotation is
// not the identity, so reading its rotation relative to bind matters.
Rig mm_rig(int channels) {
  Rig rig;
  Skeleton& s = rig.skeleton;
  s.names = {"neck", "head"};
  s.parents = {-1, 0};
  s.gltf_nodes = {0, 1};
  Trs root, head;
  head.translation = Eigen::Vector3d(0, 0.2, 0);
  head.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  s.bind_local = {root, head};
  s.default_local = s.bind_local;
  s.root_parent_world = {Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity()};
  s.deforming = {1, 1};
  rig.mesh.positions.setZero(1, 3);
  rig.mesh.normals.setZero(1, 3);
  MorphGroup g;
  g.name = "face";
  g.first_vertex = 0;
  g.vertex_count = 1;
  for (int c = 0; c < channels; ++c) {
    MorphTarget t;
    t.name = "t" + std::to_string(c);
    t.position_deltas.setZero(1, 3);
    g.targets.push_back(t);
  }
  g.default_weights.assign(channels, 0.0f);
  if (channels > 0) rig.mesh.morphs.push_back(g);
  return rig;
}

// A clip keying the head at `angles` (relative to bind) and, when `laws` is given, the group's weights.
Clip mm_clip(const Rig& rig, const std::vector<JointAngles>& angles, const std::vector<MmLaw>* laws) {
  Clip clip;
  clip.name = laws ? "expressions" : "nod";
  Track t;
  t.joint = 1;
  WeightTrack w;
  w.group = 0;
  for (size_t k = 0; k < angles.size(); ++k) {
    const double time = 0.1 * static_cast<double>(k);
    t.times.push_back(time);
    w.times.push_back(time);
    const Eigen::Quaterniond q = rig.skeleton.bind_local[1].rotation * joint_rotation(angles[k]);
    t.values.emplace_back(q.x(), q.y(), q.z(), q.w());
    if (laws)
      for (const MmLaw& law : *laws) w.values.push_back(static_cast<float>(law.weight(angles[k])));
    clip.key_times.push_back(time);
  }
  clip.tracks.push_back(t);
  if (laws) clip.weight_tracks.push_back(w);
  clip.duration = clip.key_times.back();
  return clip;
}

std::vector<JointAngles> mm_random_angles(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> twist(-0.5, 0.5), bend(-0.8, 0.8);
  std::vector<JointAngles> out;
  for (int i = 0; i < n; ++i) {
    const double t = twist(rng);
    out.push_back({t, bend(rng), bend(rng), t});  // a pose-like even twist split
  }
  return out;
}

}  // namespace

TEST_CASE("morph mapping: checks refuse bad channels, sources, angles and plan parts", "[core][morph_mapping]") {
  MorphMapping m;
  m.sources = {{MorphSourceKind::kFreeJoint, 0}};
  m.rows = {mm_row(0, MorphAngle::kBendA, 0, 0, 45)};
  CHECK(check_morph_mapping(m, 4).ok());

  SECTION("channel out of range") {
    m.rows[0].channel = 4;
    const Status s = check_morph_mapping(m, 4);
    REQUIRE(!s.ok());
    CHECK(s.error() == "morph mapping: rows[0].channel: 4 is not a morph channel (the character has 4)");
    m.rows[0].channel = -1;
    CHECK(!check_morph_mapping(m, 4).ok());
    m.rows[0].channel = 0;
    CHECK(!check_morph_mapping(m, 0).ok());  // a character without morphs
  }
  SECTION("source missing") {
    m.rows.push_back(mm_row(1, MorphAngle::kTwist, 1, 0, 45));
    const Status s = check_morph_mapping(m, 4);
    REQUIRE(!s.ok());
    CHECK(s.error() == "morph mapping: rows[1].source: 1 is not a source of the mapping (it has 1)");
    m.sources[0].index = -2;
    m.rows.pop_back();
    CHECK(check_morph_mapping(m, 4).error() == "morph mapping: sources[0].index: -2 is negative");
  }
  SECTION("equal or non-finite angles") {
    m.rows[0].angle_one = m.rows[0].angle_zero;
    CHECK(check_morph_mapping(m, 4).error().find("must differ") != std::string::npos);
    m.rows[0].angle_one = std::nan("");
    CHECK(check_morph_mapping(m, 4).error().find("finite") != std::string::npos);
    m.rows[0].angle_one = 1.0;
    m.rows[0].angle = static_cast<MorphAngle>(9);
    CHECK(check_morph_mapping(m, 4).error().find("unknown angle") != std::string::npos);
  }
  SECTION("a plan joint that is a splitter or absent") {
    const Plan plan = test::branching_test_plan();
    int splitter = -1;
    for (size_t p = 0; p < plan.parts.size(); ++p)
      if (plan.parts[p].kind == PartKind::kSplitter) splitter = static_cast<int>(p);
    REQUIRE(splitter >= 0);
    m.sources[0] = {MorphSourceKind::kPlanJoint, splitter};
    CHECK(check_morph_mapping(m, 4).ok());  // without the plan the index cannot be judged
    CHECK(check_morph_mapping(m, 4, &plan).error().find("is a splitter") != std::string::npos);
    m.sources[0].index = static_cast<int>(plan.parts.size());
    CHECK(check_morph_mapping(m, 4, &plan).error().find("the plan has no part") != std::string::npos);
    m.sources[0].index = 0;
    CHECK(check_morph_mapping(m, 4, &plan).ok());
  }
}

TEST_CASE("morph mapping: evaluation refuses mismatched inputs and leaves the weights untouched",
          "[core][morph_mapping]") {
  MorphMapping m;
  m.sources = {{MorphSourceKind::kSlider, 0}};
  m.rows = {mm_row(0, MorphAngle::kBendA, 2, 0, 45)};
  std::vector<float> w = {0.25f, 0.5f, 0.75f};
  const JointAngles a{0, 30 * kMmDeg, 0, 0};
  CHECK(!evaluate_morph_mapping(m, {}, w).ok());  // source missing
  const std::vector<JointAngles> two = {a, a};
  CHECK(!evaluate_morph_mapping(m, two, w).ok());
  std::vector<float> short_w = {0.25f, 0.5f};
  const Status s = evaluate_morph_mapping(m, std::span(&a, 1), short_w);
  REQUIRE(!s.ok());
  CHECK(s.error().find("rows[0].channel: 2 is not a morph channel (the character has 2)") != std::string::npos);
  CHECK(w == std::vector<float>{0.25f, 0.5f, 0.75f});
  CHECK(short_w == std::vector<float>{0.25f, 0.5f});
}

TEST_CASE("morph mapping: a row maps its angle range linearly, the channel is clamped to [0, 1]",
          "[core][morph_mapping]") {
  MorphMapping m;
  m.sources = {{MorphSourceKind::kFreeJoint, 0}};
  m.rows = {mm_row(0, MorphAngle::kBendA, 0, 10, 50), mm_row(0, MorphAngle::kBendA, 1, 0, -40)};
  std::vector<float> w(3, 0.5f);
  auto at = [&](double bend_deg) {
    const JointAngles a{0, bend_deg * kMmDeg, 0, 0};
    std::fill(w.begin(), w.end(), 0.5f);
    REQUIRE(evaluate_morph_mapping(m, std::span(&a, 1), w).ok());
    return w;
  };
  CHECK(at(30)[0] == Approx(0.5));
  CHECK(at(30)[1] == 0.0f);       // clamped below
  CHECK(at(30)[2] == 0.5f);       // undriven: kept
  CHECK(at(80)[0] == 1.0f);       // clamped above
  CHECK(at(10)[0] == 0.0f);
  CHECK(at(-20)[1] == Approx(0.5));
  CHECK(at(-90)[1] == 1.0f);
  CHECK(at(-90)[0] == 0.0f);
}

TEST_CASE("morph mapping: rows of one channel add up, from several sources and angles", "[core][morph_mapping]") {
  MorphMapping m;
  m.sources = {{MorphSourceKind::kFreeJoint, 0}, {MorphSourceKind::kSlider, 1}};
  m.rows = {mm_row(0, MorphAngle::kTwist, 0, 0, 40), mm_row(1, MorphAngle::kBendB, 0, 0, 20),
            mm_row(0, MorphAngle::kTwist1, 1, 0, 10), mm_row(0, MorphAngle::kTwist2, 1, 0, -10)};
  std::vector<float> w(2, 0.0f);
  // twist = 10 + 6 = 16 deg -> 0.4; bend b 6 deg -> 0.3: 0.7.
  std::vector<JointAngles> a = {{10 * kMmDeg, 0, 0, 6 * kMmDeg}, {0, 0, 6 * kMmDeg, 0}};
  REQUIRE(evaluate_morph_mapping(m, a, w).ok());
  CHECK(w[0] == Approx(0.7));
  CHECK(w[1] == Approx(0.4));  // 1.0 (twist 1, clamped only in the sum) - 0.6 (twist 2 against it)
  a[1].bend_b = -4 * kMmDeg;     // a negative term cancels part of the other: 0.4 - 0.2
  REQUIRE(evaluate_morph_mapping(m, a, w).ok());
  CHECK(w[0] == Approx(0.2));
  a[1].bend_b = 30 * kMmDeg;  // 0.4 + 1.5: the sum is clamped
  REQUIRE(evaluate_morph_mapping(m, a, w).ok());
  CHECK(w[0] == 1.0f);
}

TEST_CASE("morph mapping: names round-trip", "[core][morph_mapping]") {
  for (MorphAngle a : {MorphAngle::kTwist1, MorphAngle::kBendA, MorphAngle::kBendB, MorphAngle::kTwist2,
                       MorphAngle::kTwist}) {
    MorphAngle back = MorphAngle::kTwist1;
    REQUIRE(parse_morph_angle(morph_angle_name(a), back));
    CHECK(back == a);
  }
  for (MorphSourceKind k : {MorphSourceKind::kFreeJoint, MorphSourceKind::kPlanJoint, MorphSourceKind::kSlider,
                            MorphSourceKind::kPoseJoint}) {
    MorphSourceKind back = MorphSourceKind::kFreeJoint;
    REQUIRE(parse_morph_source_kind(morph_source_kind_name(k), back));
    CHECK(back == k);
  }
  MorphAngle a;
  CHECK(!parse_morph_angle("bend c", a));
  MorphSourceKind k;
  CHECK(!parse_morph_source_kind("", k));
}

TEST_CASE("morph mapping: the paper's default (V smiles, ^ frowns, twist opens, bend b the fourth)",
          "[core][morph_mapping]") {
  const MorphSource src{MorphSourceKind::kFreeJoint, 0};
  CHECK(default_morph_mapping(0, src).rows.empty());
  CHECK(default_morph_mapping(2, src).rows.size() == 2);
  const MorphMapping m = default_morph_mapping(6, src);
  REQUIRE(check_morph_mapping(m, 6).ok());
  REQUIRE(m.rows.size() == 4);
  std::vector<float> w(6, 0.25f);
  const JointAngles smile{0, 45 * kMmDeg, 0, 0};
  REQUIRE(evaluate_morph_mapping(m, std::span(&smile, 1), w).ok());
  CHECK(w == std::vector<float>{1, 0, 0, 0, 0.25f, 0.25f});
  const JointAngles frown_open{10 * kMmDeg, -22.5 * kMmDeg, 9 * kMmDeg, 12.5 * kMmDeg};
  REQUIRE(evaluate_morph_mapping(m, std::span(&frown_open, 1), w).ok());
  CHECK(w[0] == 0.0f);
  CHECK(w[1] == Approx(0.5));
  CHECK(w[2] == Approx(0.5));  // the whole twist, 10 + 12.5 degrees
  CHECK(w[3] == Approx(0.2));
}

TEST_CASE("morph fit: refuses empty samples, mismatched sizes and rigs without morphs or the joint",
          "[core][morph_mapping]") {
  const std::vector<float> base(2, 0.0f);
  CHECK(fit_morph_mapping({}, Eigen::MatrixXd(0, 2), base, {}).error() == "morph fit: no sample poses to fit");
  const std::vector<JointAngles> a(3);
  CHECK(!fit_morph_mapping(a, Eigen::MatrixXd::Zero(3, 1), base, {}).ok());
  CHECK(!fit_morph_mapping(a, Eigen::MatrixXd::Zero(2, 2), base, {}).ok());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(3, 2);
  nan(1, 1) = std::nan("");
  CHECK(!fit_morph_mapping(a, nan, base, {}).ok());

  const Rig no_morphs = mm_rig(0);
  CHECK(propose_morph_mapping(no_morphs, {}, morph_fit_joint_of_skeleton(no_morphs.skeleton, 1)).error() ==
        "morph proposal: the character has no morph targets");
  const Rig rig = mm_rig(4);
  CHECK(!propose_morph_mapping(rig, {}, morph_fit_joint_of_skeleton(rig.skeleton, 2)).ok());
  CHECK(!propose_morph_mapping(rig, {}, MorphFitJoint{}).ok());
  const Plan plan = test::branching_test_plan();
  CHECK(!morph_fit_joint_of_plan(plan, -1).ok());
  CHECK(!morph_fit_joint_of_plan(plan, static_cast<int>(plan.parts.size())).ok());
}

TEST_CASE("morph fit: recovers an exact clamped-linear law of the angles to 1e-9", "[core][morph_mapping]") {
  const std::vector<MmLaw>& laws = mm_laws();
  const int channels = static_cast<int>(laws.size());
  const std::vector<JointAngles> angles = mm_random_angles(80, 11);
  Eigen::MatrixXd w(80, channels);
  for (int i = 0; i < 80; ++i)
    for (int c = 0; c < channels; ++c) w(i, c) = laws[c].weight(angles[i]);
  const std::vector<float> base(channels, 0.0f);
  const MorphSource src{MorphSourceKind::kPoseJoint, 1};
  auto fit = fit_morph_mapping(angles, w, base, src);
  REQUIRE(fit.ok());
  REQUIRE(check_morph_mapping(fit->mapping, channels).ok());
  CHECK(fit->fitted);
  CHECK(fit->sample_count == 80);
  CHECK(fit->mapping.sources == std::vector<MorphSource>{src});
  // One row per angle a law uses, none for the flat channel.
  std::vector<int> rows_of(channels, 0);
  for (const MorphMappingRow& r : fit->mapping.rows) ++rows_of[r.channel];
  CHECK(rows_of == std::vector<int>{1, 2, 2, 0, 1});
  // The rows add up to the law's linear part everywhere (held-out angles, also where it is clamped).
  for (const JointAngles& a : mm_random_angles(50, 12))
    for (int c = 0; c < channels; ++c)
      if (c != 3) REQUIRE(std::abs(mm_row_sum(fit->mapping, c, a) - laws[c].linear(a)) < 1e-9);
  CHECK(fit->rms < 1e-7);  // evaluated in float
  CHECK(fit->max_error < 1e-6);
  REQUIRE(fit->channel_rms.size() == static_cast<size_t>(channels));
  // The constant is on the dominant row: channel 0 is 0 at bend a = -0.1 / 1.2 and 1 at 0.9 / 1.2.
  for (const MorphMappingRow& r : fit->mapping.rows)
    if (r.channel == 0) {
      CHECK(r.angle == MorphAngle::kBendA);
      CHECK(r.angle_zero == Approx(-0.1 / 1.2).margin(1e-12));
      CHECK(r.angle_one == Approx(0.9 / 1.2).margin(1e-12));
    }
}

TEST_CASE("morph fit: weights the angles do not explain leave a reported error", "[core][morph_mapping]") {
  const std::vector<JointAngles> angles = mm_random_angles(40, 5);
  Eigen::MatrixXd w(40, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 40; ++i) w(i, 0) = std::clamp(1.1 * angles[i].bend_a + 0.4 + 0.2 * (u(rng) - 0.5), 0.0, 1.0);
  const std::vector<float> base(1, 0.0f);
  auto fit = fit_morph_mapping(angles, w, base, {});
  REQUIRE(fit.ok());
  CHECK(fit->rms > 0.01);   // the noise (uniform, 0.2 wide: RMS 0.058 where not clamped) remains
  CHECK(fit->rms < 0.07);
  CHECK(fit->max_error < 0.15);
  CHECK(fit->channel_rms[0] == Approx(fit->rms));
}

TEST_CASE("morph proposal: fits the head's angles relative to bind from the clips that animate weights",
          "[core][morph_mapping]") {
  const std::vector<MmLaw>& laws = mm_laws();
  const int channels = static_cast<int>(laws.size());
  Rig rig = mm_rig(channels);
  rig.clips.push_back(mm_clip(rig, mm_random_angles(40, 21), &laws));
  // A clip without weight tracks whose head angles would contradict the laws: not a sample of the fit.
  std::vector<JointAngles> nod(6);
  for (int k = 0; k < 6; ++k) nod[k].bend_a = 0.1 * k;
  rig.clips.push_back(mm_clip(rig, nod, nullptr));
  const MorphSource src{MorphSourceKind::kFreeJoint, 0};
  auto fit = propose_morph_mapping(rig, src, morph_fit_joint_of_skeleton(rig.skeleton, 1));
  REQUIRE(fit.ok());
  CHECK(fit->fitted);
  CHECK(fit->sample_count == 40);
  // Not to 1e-9 here: weights are stored as floats (6e-8), and the inverse's tie-breaks (joint_angles.h:
  // small bends are preferred over an exactly even twist split) move the angles it reads by ~1e-6.
  for (const JointAngles& a : mm_random_angles(20, 22))
    for (int c = 0; c < channels; ++c)
      if (c != 3) REQUIRE(std::abs(mm_row_sum(fit->mapping, c, a) - laws[c].linear(a)) < 1e-4);
  CHECK(fit->rms < 1e-5);

  // Reading the rotation without undoing the bind gives other angles: the fit is then far worse.
  auto wrong = propose_morph_mapping(rig, src, MorphFitJoint{1});
  REQUIRE(wrong.ok());
  CHECK(wrong->rms > 100 * fit->rms + 1e-3);

  // Sample poses that carry their weights are used as they are.
  rig.samples = sample_poses(rig.skeleton, rig.clips, DuplicateThresholds{}, nullptr, rig.mesh.morphs);
  REQUIRE(rig.samples.front().pose.weights.size() == static_cast<size_t>(channels));
  auto again = propose_morph_mapping(rig, src, morph_fit_joint_of_skeleton(rig.skeleton, 1));
  REQUIRE(again.ok());
  CHECK(again->mapping == fit->mapping);
}

TEST_CASE("morph proposal: without clips that animate weights it is the paper's default", "[core][morph_mapping]") {
  Rig rig = mm_rig(4);
  std::vector<JointAngles> nod(5);
  for (int k = 0; k < 5; ++k) nod[k].twist1 = 0.1 * k;
  rig.clips.push_back(mm_clip(rig, nod, nullptr));
  const MorphSource src{MorphSourceKind::kSlider, 0};
  auto fit = propose_morph_mapping(rig, src, morph_fit_joint_of_skeleton(rig.skeleton, 1));
  REQUIRE(fit.ok());
  CHECK(!fit->fitted);
  CHECK(fit->sample_count == 0);
  CHECK(fit->mapping == default_morph_mapping(4, src));
}
