#include "core/device/morph_mapping.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/QR>

#include "core/rig/morphing.h"
#include "core/rig/sample_poses.h"

namespace tangible {

namespace {

constexpr double kMinSpan = 1e-6;  // radians between a row's two angles
constexpr int kFitAngles = 3;      // twist (sum), bend a, bend b
constexpr MorphAngle kFitAngle[kFitAngles] = {MorphAngle::kTwist, MorphAngle::kBendA, MorphAngle::kBendB};

Error mapping_error(const std::string& what) { return Error("morph mapping: " + what); }

bool angle_known(MorphAngle a) { return static_cast<unsigned>(a) <= static_cast<unsigned>(MorphAngle::kTwist); }

// The first problem of a row, or "" (no allocation when it has none).
std::string row_problem(const MorphMappingRow& r, size_t i, size_t source_count, size_t channel_count) {
  const std::string at = "rows[" + std::to_string(i) + "]";
  if (r.source < 0 || static_cast<size_t>(r.source) >= source_count)
    return at + ".source: " + std::to_string(r.source) + " is not a source of the mapping (it has " +
           std::to_string(source_count) + ")";
  if (!angle_known(r.angle)) return at + ".angle: unknown angle " + std::to_string(static_cast<int>(r.angle));
  if (r.channel < 0 || static_cast<size_t>(r.channel) >= channel_count)
    return at + ".channel: " + std::to_string(r.channel) + " is not a morph channel (the character has " +
           std::to_string(channel_count) + ")";
  if (!std::isfinite(r.angle_zero) || !std::isfinite(r.angle_one))
    return at + ": the angles for weight 0 and 1 must be finite";
  if (std::abs(r.angle_one - r.angle_zero) < kMinSpan)
    return at + ": the angles for weight 0 and 1 must differ (by at least 1e-6 rad)";
  return {};
}

bool row_ok(const MorphMappingRow& r, size_t source_count, size_t channel_count) {
  return r.source >= 0 && static_cast<size_t>(r.source) < source_count && angle_known(r.angle) && r.channel >= 0 &&
         static_cast<size_t>(r.channel) < channel_count && std::isfinite(r.angle_zero) &&
         std::isfinite(r.angle_one) && std::abs(r.angle_one - r.angle_zero) >= kMinSpan;
}

// One channel's clamped least-squares fit on the columns `terms` of x (#N x 3, the fit angles).
struct ChannelFit {
  double constant = 0.0;
  std::array<double, kFitAngles> gain{0, 0, 0};
  double sum_squares = 0.0;  // of the clamped residual
};

ChannelFit fit_channel(const Eigen::MatrixXd& x, const Eigen::VectorXd& w, const std::vector<int>& terms,
                       int max_iterations) {
  const Eigen::Index n = x.rows();
  const Eigen::Index k = static_cast<Eigen::Index>(terms.size()) + 1;
  Eigen::MatrixXd design(n, k);
  design.col(0).setOnes();
  for (size_t t = 0; t < terms.size(); ++t) design.col(static_cast<Eigen::Index>(t) + 1) = x.col(terms[t]);

  std::vector<char> active(n, 1), next(n);
  ChannelFit best;
  best.sum_squares = std::numeric_limits<double>::infinity();
  for (int it = 0; it < std::max(1, max_iterations); ++it) {
    Eigen::Index m = 0;
    for (Eigen::Index i = 0; i < n; ++i) m += active[i];
    if (m == 0) break;
    Eigen::MatrixXd a(m, k);
    Eigen::VectorXd b(m);
    for (Eigen::Index i = 0, r = 0; i < n; ++i)
      if (active[i]) {
        a.row(r) = design.row(i);
        b[r++] = w[i];
      }
    const Eigen::VectorXd theta = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(a).solve(b);
    const Eigen::VectorXd prediction = design * theta;
    double ss = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double e = std::clamp(prediction[i], 0.0, 1.0) - w[i];
      ss += e * e;
      // A sample at a bound that the fit already passes beyond is exact after the clamp: leave it out.
      next[i] = !((w[i] <= 0.0 && prediction[i] <= 0.0) || (w[i] >= 1.0 && prediction[i] >= 1.0));
    }
    if (ss < best.sum_squares) {
      best.sum_squares = ss;
      best.constant = theta[0];
      best.gain = {0, 0, 0};
      for (size_t t = 0; t < terms.size(); ++t) best.gain[terms[t]] = theta[static_cast<Eigen::Index>(t) + 1];
    }
    if (next == active) break;
    active.swap(next);
  }
  return best;
}

}  // namespace

const char* morph_source_kind_name(MorphSourceKind kind) {
  switch (kind) {
    case MorphSourceKind::kFreeJoint: return "free joint";
    case MorphSourceKind::kPlanJoint: return "plan joint";
    case MorphSourceKind::kSlider: return "slider";
    case MorphSourceKind::kPoseJoint: return "pose joint";
  }
  return "?";
}

const char* morph_angle_name(MorphAngle angle) {
  switch (angle) {
    case MorphAngle::kTwist1: return "twist 1";
    case MorphAngle::kBendA: return "bend a";
    case MorphAngle::kBendB: return "bend b";
    case MorphAngle::kTwist2: return "twist 2";
    case MorphAngle::kTwist: return "twist";
  }
  return "?";
}

bool parse_morph_source_kind(const std::string& name, MorphSourceKind& kind) {
  for (MorphSourceKind k : {MorphSourceKind::kFreeJoint, MorphSourceKind::kPlanJoint, MorphSourceKind::kSlider,
                            MorphSourceKind::kPoseJoint})
    if (name == morph_source_kind_name(k)) return kind = k, true;
  return false;
}

bool parse_morph_angle(const std::string& name, MorphAngle& angle) {
  for (MorphAngle a : {MorphAngle::kTwist1, MorphAngle::kBendA, MorphAngle::kBendB, MorphAngle::kTwist2,
                       MorphAngle::kTwist})
    if (name == morph_angle_name(a)) return angle = a, true;
  return false;
}

double morph_angle_value(const JointAngles& a, MorphAngle angle) {
  switch (angle) {
    case MorphAngle::kTwist1: return a.twist1;
    case MorphAngle::kBendA: return a.bend_a;
    case MorphAngle::kBendB: return a.bend_b;
    case MorphAngle::kTwist2: return a.twist2;
    case MorphAngle::kTwist: return a.twist1 + a.twist2;
  }
  return 0.0;
}

Status check_morph_mapping(const MorphMapping& mapping, int channel_count, const Plan* plan) {
  for (size_t s = 0; s < mapping.sources.size(); ++s) {
    const MorphSource& src = mapping.sources[s];
    const std::string at = "sources[" + std::to_string(s) + "]";
    if (static_cast<unsigned>(src.kind) > static_cast<unsigned>(MorphSourceKind::kPoseJoint))
      return mapping_error(at + ".kind: unknown kind " + std::to_string(static_cast<int>(src.kind)));
    if (src.index < 0) return mapping_error(at + ".index: " + std::to_string(src.index) + " is negative");
    if (plan && src.kind == MorphSourceKind::kPlanJoint) {
      if (static_cast<size_t>(src.index) >= plan->parts.size())
        return mapping_error(at + ".index: the plan has no part " + std::to_string(src.index) + " (it has " +
                             std::to_string(plan->parts.size()) + ")");
      if (plan->parts[src.index].kind != PartKind::kJoint)
        return mapping_error(at + ".index: plan part " + std::to_string(src.index) + " (" +
                             plan->parts[src.index].label + ") is a splitter, not a joint");
    }
  }
  const size_t channels = static_cast<size_t>(std::max(0, channel_count));
  for (size_t i = 0; i < mapping.rows.size(); ++i)
    if (std::string p = row_problem(mapping.rows[i], i, mapping.sources.size(), channels); !p.empty())
      return mapping_error(p);
  return {};
}

Status evaluate_morph_mapping(const MorphMapping& mapping, std::span<const JointAngles> source_angles,
                              std::span<float> weights) {
  if (source_angles.size() != mapping.sources.size())
    return mapping_error("got angles of " + std::to_string(source_angles.size()) + " sources for " +
                         std::to_string(mapping.sources.size()));
  for (size_t i = 0; i < mapping.rows.size(); ++i)
    if (!row_ok(mapping.rows[i], mapping.sources.size(), weights.size()))
      return mapping_error(row_problem(mapping.rows[i], i, mapping.sources.size(), weights.size()));
  // Each channel once, at its first row: the sum of all its rows, clamped (no scratch: the table is short).
  for (size_t i = 0; i < mapping.rows.size(); ++i) {
    const int channel = mapping.rows[i].channel;
    bool first = true;
    for (size_t j = 0; j < i && first; ++j) first = mapping.rows[j].channel != channel;
    if (!first) continue;
    double sum = 0.0;
    for (size_t j = i; j < mapping.rows.size(); ++j) {
      const MorphMappingRow& r = mapping.rows[j];
      if (r.channel != channel) continue;
      const double x = morph_angle_value(source_angles[r.source], r.angle);
      sum += (x - r.angle_zero) / (r.angle_one - r.angle_zero);
    }
    weights[channel] = static_cast<float>(std::clamp(sum, 0.0, 1.0));
  }
  return {};
}

MorphMapping default_morph_mapping(int channel_count, const MorphSource& source) {
  const double full = 45.0 * std::numbers::pi / 180.0;
  const MorphMappingRow rows[4] = {{0, MorphAngle::kBendA, 0, 0.0, full},
                                   {0, MorphAngle::kBendA, 1, 0.0, -full},
                                   {0, MorphAngle::kTwist, 2, 0.0, full},
                                   {0, MorphAngle::kBendB, 3, 0.0, full}};
  MorphMapping m;
  m.sources = {source};
  for (int c = 0; c < std::min(4, channel_count); ++c) m.rows.push_back(rows[c]);
  return m;
}

MorphFitJoint morph_fit_joint_of_skeleton(const Skeleton& skeleton, int joint) {
  MorphFitJoint j;
  j.joint = joint;
  if (joint >= 0 && joint < skeleton.joint_count()) j.pre = skeleton.bind_local[joint].rotation.normalized();
  return j;
}

Result<MorphFitJoint> morph_fit_joint_of_plan(const Plan& plan, int part) {
  if (part < 0 || static_cast<size_t>(part) >= plan.parts.size())
    return Error("morph proposal: the plan has no part " + std::to_string(part));
  const PlanPart& p = plan.parts[part];
  if (p.kind != PartKind::kJoint) return Error("morph proposal: plan part " + p.label + " is not a joint");
  MorphFitJoint j;
  j.joint = p.joint;
  j.pre = p.pre.normalized();
  j.post = p.post.normalized();
  return j;
}

Result<MorphFit> fit_morph_mapping(std::span<const JointAngles> angles, const Eigen::MatrixXd& weights,
                                   std::span<const float> base, const MorphSource& source,
                                   const MorphFitOptions& options) {
  const Eigen::Index n = static_cast<Eigen::Index>(angles.size());
  const Eigen::Index channels = static_cast<Eigen::Index>(base.size());
  if (n == 0) return Error("morph fit: no sample poses to fit");
  if (weights.rows() != n || weights.cols() != channels)
    return Error("morph fit: weights are " + std::to_string(weights.rows()) + " x " +
                 std::to_string(weights.cols()) + ", expected " + std::to_string(n) + " samples x " +
                 std::to_string(channels) + " channels");
  if (!weights.allFinite()) return Error("morph fit: a sample weight is not finite");
  Eigen::MatrixXd x(n, kFitAngles);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < kFitAngles; ++k) {
      x(i, k) = morph_angle_value(angles[i], kFitAngle[k]);
      if (!std::isfinite(x(i, k))) return Error("morph fit: sample " + std::to_string(i) + ": an angle is not finite");
    }
  const Eigen::VectorXd range = x.colwise().maxCoeff() - x.colwise().minCoeff();

  MorphFit fit;
  fit.fitted = true;
  fit.sample_count = static_cast<int>(n);
  fit.mapping.sources = {source};
  for (Eigen::Index c = 0; c < channels; ++c) {
    const Eigen::VectorXd w = weights.col(c);
    if (w.maxCoeff() - w.minCoeff() < options.flat_channel) continue;  // left at its default weight
    std::vector<int> terms;
    // An angle that hardly varies over the samples (round-off of a joint that does not turn) explains
    // nothing: its gain would be huge and its row's angles for weight 0 and 1 closer than kMinSpan.
    constexpr double kMinAngleRange = 1e-3;  // radians, 0.06 degrees
    for (int k = 0; k < kFitAngles; ++k)
      if (range[k] > kMinAngleRange) terms.push_back(k);
    ChannelFit f = fit_channel(x, w, terms, options.max_iterations);
    // Prune the terms that hardly change the weight, then refit with the rest (until none is pruned).
    for (;;) {
      std::vector<int> kept;
      for (int k : terms)
        if (const double v = std::abs(f.gain[k]) * range[k];
            v >= options.term_threshold && v > 0.0 && std::abs(f.gain[k]) * kMinSpan < 1.0)
          kept.push_back(k);
      if (kept.size() == terms.size()) break;
      terms = kept;
      if (terms.empty()) break;
      f = fit_channel(x, w, terms, options.max_iterations);
    }
    if (terms.empty()) continue;  // nothing the angles explain: the default weight stays
    int dominant = terms[0];
    for (int k : terms)
      if (std::abs(f.gain[k]) * range[k] > std::abs(f.gain[dominant]) * range[dominant]) dominant = k;
    for (int k : terms) {
      MorphMappingRow r;
      r.source = 0;
      r.angle = kFitAngle[k];
      r.channel = static_cast<int>(c);
      // gain * (x - zero) summed over the rows must equal constant + sum gain * x.
      r.angle_zero = k == dominant ? -f.constant / f.gain[k] : 0.0;
      r.angle_one = r.angle_zero + 1.0 / f.gain[k];
      fit.mapping.rows.push_back(r);
    }
  }

  // The error of the mapping as evaluated (what the user will see), against every sample.
  fit.channel_rms.assign(channels, 0.0);
  std::vector<float> w(base.begin(), base.end());
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::copy(base.begin(), base.end(), w.begin());
    if (Status s = evaluate_morph_mapping(fit.mapping, angles.subspan(i, 1), w); !s)
      return Error("morph fit: " + s.error());  // cannot happen: the rows are made valid above
    for (Eigen::Index c = 0; c < channels; ++c) {
      const double e = static_cast<double>(w[c]) - weights(i, c);
      fit.channel_rms[c] += e * e;
      total += e * e;
      fit.max_error = std::max(fit.max_error, std::abs(e));
    }
  }
  for (double& r : fit.channel_rms) r = std::sqrt(r / static_cast<double>(n));
  fit.rms = channels > 0 ? std::sqrt(total / static_cast<double>(n * channels)) : 0.0;
  return fit;
}

Result<MorphFit> propose_morph_mapping(const Rig& rig, const MorphSource& source, const MorphFitJoint& joint,
                                       const MorphFitOptions& options) {
  const int channels = rig.mesh.morph_channel_count();
  if (channels == 0) return Error("morph proposal: the character has no morph targets");
  if (joint.joint < 0 || joint.joint >= rig.skeleton.joint_count())
    return Error("morph proposal: joint " + std::to_string(joint.joint) + " is not in the skeleton (it has " +
                 std::to_string(rig.skeleton.joint_count()) + " joints)");
  // The samples of the clips that animate weights (a rig made in memory may have none listed: then every
  // key of its clips).
  std::vector<SamplePose> listed;
  const std::vector<SamplePose>* samples = &rig.samples;
  if (rig.samples.empty()) {
    listed = sample_poses(rig.skeleton, rig.clips, DuplicateThresholds{}, nullptr, rig.mesh.morphs);
    samples = &listed;
  }
  std::vector<JointAngles> angles;
  std::vector<std::vector<float>> sample_weights;
  const Eigen::Quaterniond pre_inverse = joint.pre.normalized().conjugate();
  const Eigen::Quaterniond post_inverse = joint.post.normalized().conjugate();
  for (const SamplePose& s : *samples) {
    if (s.clip < 0 || static_cast<size_t>(s.clip) >= rig.clips.size()) continue;
    const Clip& clip = rig.clips[s.clip];
    if (clip.weight_tracks.empty()) continue;
    if (static_cast<size_t>(joint.joint) >= s.pose.local.size()) continue;
    std::vector<float> w = s.pose.weights;
    if (static_cast<int>(w.size()) != channels) sample_clip_weights(rig.mesh.morphs, clip, s.time, w);
    const Eigen::Quaterniond r = (pre_inverse * s.pose.local[joint.joint].rotation.normalized() * post_inverse).normalized();
    angles.push_back(joint_angles_from_rotation(r));
    sample_weights.push_back(std::move(w));
  }
  if (angles.empty()) {
    MorphFit fit;
    fit.mapping = default_morph_mapping(channels, source);
    fit.channel_rms.assign(channels, 0.0);
    return fit;
  }
  Eigen::MatrixXd wm(static_cast<Eigen::Index>(angles.size()), channels);
  for (size_t i = 0; i < sample_weights.size(); ++i)
    for (int c = 0; c < channels; ++c) wm(static_cast<Eigen::Index>(i), c) = sample_weights[i][c];
  const std::vector<float> base = default_morph_weights(rig.mesh.morphs);
  return fit_morph_mapping(angles, wm, base, source, options);
}

}  // namespace tangible
