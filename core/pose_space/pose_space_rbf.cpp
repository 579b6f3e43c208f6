#include "core/pose_space/pose_space_rbf.h"

#include <Eigen/LU>
#include <cassert>
#include <cmath>
#include <limits>

namespace tangible {

double PoseSpaceRbf::kernel(double r) const {
  switch (options_.kernel) {
    case RbfKernel::kLinear:
      return r;
    case RbfKernel::kCubic:
      return r * r * r;
    case RbfKernel::kGaussian:
      return std::exp(-(r / width_) * (r / width_));
  }
  return r;
}

Status PoseSpaceRbf::build(const PoseSpaceSamples& samples) {
  if (!(options_.regulariser >= 0)) return Error{"rbf: the regulariser must be >= 0"};
  if (!(options_.width_scale > 0)) return Error{"rbf: the Gaussian width scale must be > 0"};
  Result<RotationBlend> blend = make_rotation_blend(samples);
  if (!blend) return Error{blend.error()};
  blend_ = std::move(*blend);
  const int S = samples.sample_count();
  const int C = static_cast<int>(samples.controlled.size());
  controlled_count_ = C;
  std::vector<Eigen::Quaterniond> all;
  for (const auto& key : samples.keys)
    for (const Eigen::Quaterniond& q : key) all.push_back(q.normalized());
  const auto key_of = [&](const std::vector<Eigen::Quaterniond>& keys, int i) {
    return std::span<const Eigen::Quaterniond>(keys).subspan(size_t(i) * C, C);
  };
  // Repeated keys (closer than kMergeDistance to an earlier distinct key) are one centre: with two equal
  // rows the system is singular, and a tiny regulariser only turns that into coefficients of size
  // 1 / lambda whose rounding (1e-16 / 1e-12) moved the weights by up to 1e-4 (measured over 200
  // fixture seeds). A merged centre's cardinal weight is shared equally by its samples.
  keys_.clear();
  std::vector<int> group(S);
  std::vector<int> members;
  for (int s = 0; s < S; ++s) {
    int g = -1;
    for (int d = 0; d < static_cast<int>(members.size()) && g < 0; ++d)
      if (rotation_distance2(key_of(all, s), key_of(keys_, d)) < kMergeDistance * kMergeDistance) g = d;
    if (g < 0) {
      g = static_cast<int>(members.size());
      members.push_back(0);
      const auto k = key_of(all, s);
      keys_.insert(keys_.end(), k.begin(), k.end());
    }
    group[s] = g;
    ++members[g];
  }
  const int D = static_cast<int>(members.size());
  weights_.assign(S, 0.0);
  k_.setZero(D);
  weights_of_kernel_.setZero(S, D);
  weights_constant_.setZero(S);
  if (S == 0) return {};

  Eigen::MatrixXd r(D, D);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) r(i, j) = std::sqrt(rotation_distance2(key_of(keys_, i), key_of(keys_, j)));
  width_ = 1.0;
  if (options_.kernel == RbfKernel::kGaussian) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < D; ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < D; ++j)
        if (j != i) nearest = std::min(nearest, r(i, j));
      if (std::isfinite(nearest)) sum += nearest, ++n;
    }
    width_ = options_.width_scale * (n > 0 ? sum / n : 1.0);
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(D + 1, D + 1);
  for (int i = 0; i < D; ++i)
    for (int j = 0; j < D; ++j) a(i, j) = kernel(r(i, j));
  const double scale = std::max(a.topLeftCorner(D, D).cwiseAbs().maxCoeff(), 1e-12);
  a.topLeftCorner(D, D).diagonal().array() += options_.regulariser * scale;
  a.block(0, D, D, 1).setOnes();
  a.block(D, 0, 1, D).setOnes();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (!lu.isInvertible()) return Error{"rbf: the system is singular (this kernel needs a regulariser here)"};
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(D + 1, D);
  rhs.topRows(D).setIdentity();
  // Column d of the solution is the coefficient vector of cardinal function d: w_d(x) = sum_j A_jd k_j + c_d.
  const Eigen::MatrixXd sol = lu.solve(rhs);
  for (int s = 0; s < S; ++s) {
    const int g = group[s];
    weights_of_kernel_.row(s) = sol.col(g).head(D).transpose() / members[g];
    weights_constant_(s) = sol(D, g) / members[g];
  }
  return {};
}

void PoseSpaceRbf::query(std::span<const Eigen::Quaterniond> controlled,
                         std::span<Eigen::Quaterniond> local_out) const {
  assert(static_cast<int>(controlled.size()) == controlled_count_);
  const int S = blend_.sample_count;
  const int C = controlled_count_;
  const int D = static_cast<int>(k_.size());
  for (int i = 0; i < D; ++i)
    k_(i) = kernel(std::sqrt(rotation_distance2(controlled, std::span(keys_).subspan(size_t(i) * C, C))));
  Eigen::Map<Eigen::VectorXd> w(weights_.data(), S);
  w.noalias() = weights_of_kernel_ * k_;
  w += weights_constant_;
  blend_rotations(blend_, weights_, controlled, local_out);
}

}  // namespace tangible
