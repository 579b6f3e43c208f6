#include "core/pose_space_rbf.h"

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
  keys_.clear();
  for (const auto& key : samples.keys)
    for (const Eigen::Quaterniond& q : key) keys_.push_back(q.normalized());
  weights_.assign(S, 0.0);
  k_.setZero(S);
  weights_of_kernel_.setZero(S, S);
  weights_constant_.setZero(S);
  if (S == 0) return {};

  Eigen::MatrixXd r(S, S);
  for (int i = 0; i < S; ++i)
    for (int j = 0; j < S; ++j)
      r(i, j) = std::sqrt(rotation_distance2(std::span(keys_).subspan(size_t(i) * C, C),
                                             std::span(keys_).subspan(size_t(j) * C, C)));
  width_ = 1.0;
  if (options_.kernel == RbfKernel::kGaussian) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < S; ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < S; ++j)
        if (j != i && r(i, j) > 1e-12) nearest = std::min(nearest, r(i, j));
      if (std::isfinite(nearest)) sum += nearest, ++n;
    }
    width_ = options_.width_scale * (n > 0 ? sum / n : 1.0);
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(S + 1, S + 1);
  for (int i = 0; i < S; ++i)
    for (int j = 0; j < S; ++j) a(i, j) = kernel(r(i, j));
  const double scale = std::max(a.topLeftCorner(S, S).cwiseAbs().maxCoeff(), 1e-12);
  a.topLeftCorner(S, S).diagonal().array() += options_.regulariser * scale;
  a.block(0, S, S, 1).setOnes();
  a.block(S, 0, 1, S).setOnes();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (!lu.isInvertible())
    return Error{"rbf: the system is singular (repeated device poses and no regulariser)"};
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(S + 1, S);
  rhs.topRows(S).setIdentity();
  // Column i of the solution is the coefficient vector of cardinal function i: w_i(x) = sum_j A_ji k_j + c_i.
  const Eigen::MatrixXd sol = lu.solve(rhs);
  weights_of_kernel_ = sol.topRows(S).transpose();
  weights_constant_ = sol.row(S).transpose();
  return {};
}

void PoseSpaceRbf::query(std::span<const Eigen::Quaterniond> controlled,
                         std::span<Eigen::Quaterniond> local_out) const {
  assert(static_cast<int>(controlled.size()) == controlled_count_);
  const int S = blend_.sample_count;
  const int C = controlled_count_;
  for (int i = 0; i < S; ++i)
    k_(i) = kernel(std::sqrt(rotation_distance2(controlled, std::span(keys_).subspan(size_t(i) * C, C))));
  Eigen::Map<Eigen::VectorXd> w(weights_.data(), S);
  w.noalias() = weights_of_kernel_ * k_;
  w += weights_constant_;
  blend_rotations(blend_, weights_, controlled, local_out);
}

}  // namespace tangible
