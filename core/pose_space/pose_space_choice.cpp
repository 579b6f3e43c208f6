#include "core/pose_space/pose_space_choice.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_auto.h"
#include "core/pose_space/pose_space_measure.h"
#include "core/pose_space/rotation_blend.h"
#include "core/reduction/pose_error.h"
#include "core/rig/transform.h"

namespace tangible {
namespace {

using Matrix4Xd = Eigen::Matrix<double, 4, Eigen::Dynamic>;

// The keys alone, as samples of a rig whose joints are the controlled ones (weights depend on the keys
// only; building on these costs nothing per joint), without sample `left_out`.
PoseSpaceSamples choice_keys_only(const PoseSpaceSamples& s, int left_out) {
  PoseSpaceSamples k;
  const int C = static_cast<int>(s.controlled.size());
  k.joint_count = C;
  for (int c = 0; c < C; ++c) k.controlled.push_back(c);
  k.rest.assign(C, Eigen::Quaterniond::Identity());
  for (int i = 0; i < s.sample_count(); ++i)
    if (i != left_out) {
      k.keys.push_back(s.keys[i]);
      k.values.push_back(s.keys[i]);
    }
  return k;
}

// #S x #S: row i = the weights of the other samples at sample i's key, the interpolator built without i.
Result<Eigen::MatrixXd> choice_held_out_weights(const std::string& method, const PoseSpaceSamples& s) {
  std::unique_ptr<PoseInterpolator> interp = make_pose_interpolator(method);
  if (!interp || method == "auto" || method == "rigid")
    return Error{"pose-space choice: '" + method + "' is not a weight-based interpolator"};
  const int S = s.sample_count();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(S, S);
  std::vector<Eigen::Quaterniond> out(s.controlled.size());
  for (int i = 0; i < S; ++i) {
    if (Status st = interp->build(choice_keys_only(s, i)); !st)
      return Error{"pose-space choice: " + method + " without sample " + std::to_string(i) + ": " +
                   st.error()};
    interp->query(s.keys[i], out);
    const std::span<const double> lw = interp->last_weights();
    if (static_cast<int>(lw.size()) != S - 1) continue;  // no sample left: nothing predicted (rest)
    for (int k = 0, o = 0; k < S; ++k)
      if (k != i) w(i, k) = lw[o++];
  }
  return w;
}

// The held-out predictions of one value source with each interpolator's held-out weights w[im] (#S x #S):
// column j * #S + i of predicted[im] is what that interpolator, built without sample i, gives joint j at
// sample i's key: the other samples' values sign-aligned as its own table aligns them (rotation_blend.h,
// over the samples it is built from), blended and normalised; rest where the source does not define the
// joint or the blend vanishes. The same arithmetic as blend_rotations, so the choice scores exactly what
// interp-eval measures.
void choice_predict(const PoseSpaceValueSource& v, const PoseSpaceSamples& s,
                    const std::vector<Eigen::MatrixXd>& w, std::vector<std::vector<Matrix4Xd>>& predicted) {
  const int S = s.sample_count();
  const int J = s.joint_count;
  std::vector<Matrix4Xd*> out;
  for (auto& p : predicted) {
    p.emplace_back(4, static_cast<Eigen::Index>(J) * S);
    out.push_back(&p.back());
  }
  Matrix4Xd q(4, S);
  Eigen::MatrixXd sign(S, S);  // sign(i, k): sample k's sign in the table built without sample i
  for (int j = 0; j < J; ++j) {
    const Eigen::Index c0 = static_cast<Eigen::Index>(j) * S;
    if (!v.defined[j]) {
      for (Matrix4Xd* p : out) p->middleCols(c0, S).colwise() = s.rest[j].normalized().coeffs();
      continue;
    }
    for (int k = 0; k < S; ++k) q.col(k) = v.values[s.measure_index[k]][j].normalized().coeffs();
    for (int i = 0; i < S; ++i) {
      const Eigen::Vector4d reference = rotation_blend_reference(q, i);
      for (int k = 0; k < S; ++k) sign(i, k) = q.col(k).dot(reference) < 0 ? -1.0 : 1.0;
    }
    for (size_t im = 0; im < w.size(); ++im) {
      auto block = out[im]->middleCols(c0, S);
      block.noalias() = q * w[im].cwiseProduct(sign).transpose();
      for (int i = 0; i < S; ++i) {
        const double n = block.col(i).norm();
        if (n > 1e-12)
          block.col(i) /= n;
        else
          block.col(i) = s.rest[j].normalized().coeffs();
      }
    }
  }
}

// Scores assignments (joint -> source, -1 = rest) of one interpolator by the position error of the
// predicted held-out poses.
class ChoiceScorer {
 public:
  // predicted[v]: 4 x (#J * #S) unit quaternions, the held-out prediction of source v per joint and sample.
  ChoiceScorer(const PoseSpaceSamples& s, const std::vector<Matrix4Xd>& predicted)
      : s_(s), m_(*s.measure), predicted_(predicted), S_(s.sample_count()), J_(s.joint_count) {
    q_.assign(S_, std::vector<Eigen::Quaterniond>(s.rest));
    for (int i = 0; i < S_; ++i)
      for (size_t k = 0; k < s.controlled.size(); ++k) q_[i][s.controlled[k]] = s.keys[i][k];
    error_.assign(S_, 0.0);
  }

  // Gives joint j `source` in the current assignment (after try_joint).
  void set_joint(int j, int source) {
    assign_[j] = source;
    for (int i = 0; i < S_; ++i) q_[i][j] = rotation(i, j, source);
  }

  // Sets the assignment and returns the summed squared error over samples.
  double set(const std::vector<int>& assign) {
    assign_ = assign;
    double sse = 0;
    for (int i = 0; i < S_; ++i) {
      for (int j = 0; j < J_; ++j) q_[i][j] = rotation(i, j, assign[j]);
      error_[i] = sample_error(i);
      sse += error_[i] * error_[i];
    }
    return sse;
  }

  // The summed squared error with joint j given `source` instead (the assignment is left unchanged).
  double try_joint(int j, int source) {
    double sse = 0;
    for (int i = 0; i < S_; ++i) {
      const Eigen::Quaterniond keep = q_[i][j];
      q_[i][j] = rotation(i, j, source);
      const double e = sample_error(i);
      q_[i][j] = keep;
      sse += e * e;
    }
    return sse;
  }

 private:
  Eigen::Quaterniond rotation(int i, int j, int source) const {
    if (source < 0) return is_controlled(j) ? q_[i][j] : s_.rest[j];
    return Eigen::Quaterniond(Eigen::Vector4d(predicted_[source].col(static_cast<Eigen::Index>(j) * S_ + i)));
  }
  bool is_controlled(int j) const {
    return std::find(s_.controlled.begin(), s_.controlled.end(), j) != s_.controlled.end();
  }
  double sample_error(int i) {
    const int t = s_.measure_index[i];
    device_pose_world(m_.skeleton, m_.model, m_.poses[t], q_[i], m_.attach_satellites, world_);
    return position_error(m_.model, world_, m_.truth[t]);
  }

  const PoseSpaceSamples& s_;
  const PoseSpaceMeasure& m_;
  const std::vector<Matrix4Xd>& predicted_;
  const int S_, J_;
  std::vector<int> assign_;
  std::vector<std::vector<Eigen::Quaterniond>> q_;  // #S x #J current predicted rotations
  std::vector<double> error_;
  Matrix4dVector world_;
};

// The whole configurations: every source on its leaf joints, and on the joints between device joints
// ("all") or not ("leaves"). The sources' own fill sets: refit:leaves defines leaves only.
struct WholeConfiguration {
  std::string suffix;
  std::vector<int> assign;
};

std::vector<WholeConfiguration> choice_whole_configurations(const PoseSpaceMeasure& m) {
  std::vector<WholeConfiguration> out;
  const int J = static_cast<int>(m.leaf.size());
  for (int v = 0; v < static_cast<int>(m.sources.size()); ++v) {
    const PoseSpaceValueSource& src = m.sources[v];
    for (const bool all : {false, true}) {
      bool between = false;  // the source defines joints that are not leaves
      for (int j = 0; j < J; ++j) between = between || (src.defined[j] && !m.leaf[j]);
      if (all && !between) continue;
      WholeConfiguration c;
      c.suffix = src.name;
      if (src.name == "sample")
        c.suffix += all ? ":all" : ":leaves";
      else if (src.name == "refit:all" && !all)
        continue;  // refit:all on leaves only is not a fit of leaves
      c.assign.assign(J, -1);
      for (int j = 0; j < J; ++j)
        if (src.defined[j] && (all || m.leaf[j])) c.assign[j] = v;
      out.push_back(std::move(c));
    }
  }
  return out;
}

double choice_residual(const PoseInterpolator& interp, const PoseSpaceSamples& data) {
  double worst = 0;
  std::vector<Eigen::Quaterniond> out(data.joint_count);
  for (int i = 0; i < data.sample_count(); ++i) {
    interp.query(data.keys[i], out);
    for (int j = 0; j < data.joint_count; ++j)
      if (!data.fill.empty() && data.fill[j]) worst = std::max(worst, quat_angle(out[j], data.values[i][j]));
  }
  return worst;
}

}  // namespace

Result<PoseSpaceChoice> choose_pose_space(const PoseSpaceSamples& samples,
                                          const PoseSpaceChoiceOptions& options) {
  if (Status st = validate_measure(samples); !st) return Error{st.error()};
  PoseSpaceChoice choice;
  const int S = samples.sample_count();
  const int J = samples.joint_count;
  choice.data = samples;
  choice.data.measure = nullptr;
  choice.data.measure_index.clear();
  if (!samples.measure || S < 2 || options.interpolators.empty()) {
    // Nothing to measure with: the given values with the linear RBF.
    choice.method = "rbf";
    choice.label = "rbf (given values, not chosen: " +
                   std::string(!samples.measure ? "no measuring data"
                               : S < 2          ? "fewer than 2 samples"
                                                : "no candidates") +
                   ")";
    choice.interpolator = make_pose_interpolator("rbf");
    if (Status st = choice.interpolator->build(choice.data); !st) return Error{st.error()};
    choice.joint_source.assign(J, -1);
    choice.sample_residual = choice_residual(*choice.interpolator, choice.data);
    return choice;
  }
  const PoseSpaceMeasure& m = *samples.measure;
  const std::vector<WholeConfiguration> wholes = choice_whole_configurations(m);
  const int V = static_cast<int>(m.sources.size());
  const size_t M = options.interpolators.size();
  std::vector<Eigen::MatrixXd> weights;
  for (const std::string& method : options.interpolators) {
    Result<Eigen::MatrixXd> w = choice_held_out_weights(method, samples);
    if (!w) return Error{w.error()};
    weights.push_back(std::move(*w));
  }
  // predicted[im][v]: the held-out predictions of source v with interpolator im.
  std::vector<std::vector<Matrix4Xd>> predicted(M);
  for (const PoseSpaceValueSource& v : m.sources) choice_predict(v, samples, weights, predicted);

  double best_sse = std::numeric_limits<double>::infinity();
  int best_method = -1;
  std::vector<int> best_assign;
  for (size_t im = 0; im < M; ++im) {
    const std::string& method = options.interpolators[im];
    ChoiceScorer scorer(samples, predicted[im]);
    for (const WholeConfiguration& c : wholes) {
      const double sse = scorer.set(c.assign);
      choice.candidates.push_back({method + ":" + c.suffix, std::sqrt(sse / S)});
      if (sse < best_sse) {
        best_sse = sse;
        best_method = static_cast<int>(im);
        best_assign = c.assign;
        choice.label = choice.candidates.back().label;
      }
    }
  }
  choice.method = options.interpolators[best_method];
  choice.loo_error = std::sqrt(best_sse / S);

  std::vector<int> assign = best_assign;
  if (options.per_joint) {
    // A joint's rotation moves its strict descendants (and, attached, the satellites anchored in its
    // subtree): joints that move no deforming joint are left as they are.
    std::vector<uint8_t> moves(J, 0);
    for (int d = 0; d < J; ++d) {
      if (!m.model.deforming[d]) continue;
      int p = d;
      for (int steps = 0; steps <= J; ++steps) {
        int up = m.skeleton.parents[p];
        if (up < 0 && m.attach_satellites && m.model.anchor[p] >= 0) up = m.model.anchor[p];
        if (up < 0) break;
        moves[up] = 1;
        p = up;
      }
    }
    ChoiceScorer scorer(samples, predicted[best_method]);
    double sse = scorer.set(assign);
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
      bool changed = false;
      for (int j = 0; j < J; ++j) {
        if (!moves[j]) continue;
        int best = assign[j];
        double best_joint = sse;
        for (int o = -1; o < V; ++o) {
          if (o == assign[j] || (o >= 0 && !m.sources[o].defined[j])) continue;
          if (o < 0 &&
              std::find(samples.controlled.begin(), samples.controlled.end(), j) != samples.controlled.end())
            continue;
          const double t = scorer.try_joint(j, o);
          if (t < best_joint) best_joint = t, best = o;
        }
        if (best != assign[j] && best_joint < sse * (1 - options.min_gain)) {
          assign[j] = best;
          scorer.set_joint(j, best);
          sse = best_joint;
          changed = true;
        }
      }
      if (!changed) break;
    }
    if (assign != best_assign) {
      choice.label = choice.method + ":per-joint";
      choice.loo_error = std::sqrt(sse / S);
      choice.candidates.push_back({choice.label, choice.loo_error});
    }
  }
  choice.measured = true;
  choice.joint_source = assign;
  choice.data.fill.assign(J, 0);
  for (int j = 0; j < J; ++j) {
    if (assign[j] < 0) continue;
    choice.data.fill[j] = 1;
    for (int i = 0; i < S; ++i)
      choice.data.values[i][j] = m.sources[assign[j]].values[samples.measure_index[i]][j];
  }
  choice.interpolator = make_pose_interpolator(choice.method);
  if (Status st = choice.interpolator->build(choice.data); !st)
    return Error{"pose-space choice: " + choice.label + ": " + st.error()};
  choice.sample_residual = choice_residual(*choice.interpolator, choice.data);
  choice.smoothing = pose_interpolator_smooths(choice.method);
  return choice;
}

const PoseSpaceChoice* pose_space_choice_of(const PoseInterpolator& interpolator) {
  const auto* a = dynamic_cast<const PoseSpaceAuto*>(&interpolator);
  return a ? a->choice() : nullptr;
}

}  // namespace tangible
