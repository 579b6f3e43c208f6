#include "core/pose_space/pose_space_delaunay.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <limits>

namespace tangible {

Status PoseSpaceDelaunay::build(const PoseSpaceSamples& samples) {
  Result<RotationBlend> blend = make_rotation_blend(samples);
  if (!blend) return Error{blend.error()};
  blend_ = std::move(*blend);
  const int S = samples.sample_count();
  const int C = static_cast<int>(samples.controlled.size());
  weights_.assign(S, 0.0);
  tri_ = Delaunay2d{};
  to_bary_.clear();
  origin_.clear();
  distinct_.clear();

  // Sign references: the first sample's key, then the mean of the aligned keys.
  reference_.assign(C, Eigen::Vector4d(0, 0, 0, 1));
  for (int c = 0; c < C && S > 0; ++c) {
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    const Eigen::Vector4d first = samples.keys[0][c].normalized().coeffs();
    for (int s = 0; s < S; ++s) {
      const Eigen::Vector4d q = samples.keys[s][c].normalized().coeffs();
      sum += q.dot(first) < 0 ? Eigen::Vector4d(-q) : q;
    }
    reference_[c] = sum.norm() > 1e-12 ? Eigen::Vector4d(sum.normalized()) : first;
  }
  Eigen::MatrixXd x(S, 4 * C);
  for (int s = 0; s < S; ++s)
    for (int c = 0; c < C; ++c) {
      const Eigen::Vector4d q = samples.keys[s][c].normalized().coeffs();
      x.row(s).segment<4>(4 * c) = (q.dot(reference_[c]) < 0 ? Eigen::Vector4d(-q) : q).transpose();
    }
  mean_ = S > 0 ? Eigen::VectorXd(x.colwise().mean().transpose()) : Eigen::VectorXd::Zero(4 * C);
  basis_.setZero(2, 4 * C);
  if (S >= 2 && C > 0) {
    const Eigen::MatrixXd centred = x.rowwise() - mean_.transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
    const Eigen::VectorXd& sv = svd.singularValues();
    // Components with (numerically) no spread are dropped, so near-collinear sets become exactly
    // collinear instead of being triangulated on rounding noise.
    const double tol = 1e-9 * std::max(1.0, sv.size() > 0 ? sv(0) : 0.0);
    for (int k = 0; k < 2 && k < sv.size(); ++k)
      if (sv(k) > tol) basis_.row(k) = svd.matrixV().col(k).transpose();
  }
  if (S == 0) return {};

  std::vector<Eigen::Vector2d> points(S);
  // (No controlled channel, C == 0: every sample sits at the origin; x has no columns to take a row of.)
  for (int s = 0; s < S; ++s)
    points[s] = C > 0 ? Eigen::Vector2d(basis_ * (x.row(s).transpose() - mean_)) : Eigen::Vector2d::Zero();
  Result<Delaunay2d> tri = delaunay_2d(points);
  if (!tri) return Error{tri.error()};
  tri_ = std::move(*tri);
  for (const auto& t : tri_.triangles) {
    const Eigen::Vector2d& a = tri_.points[t[0]];
    Eigen::Matrix2d m;
    m.col(0) = tri_.points[t[1]] - a;
    m.col(1) = tri_.points[t[2]] - a;
    to_bary_.push_back(m.inverse());
    origin_.push_back(a);
  }
  if (tri_.dimension == 0) {
    // Every point coincides: the samples cannot be told apart, so they are averaged.
    for (int s = 0; s < S; ++s) distinct_.push_back(s);
  }
  return {};
}

Eigen::Vector2d PoseSpaceDelaunay::project(std::span<const Eigen::Quaterniond> controlled) const {
  assert(controlled.size() == reference_.size());
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (size_t c = 0; c < controlled.size(); ++c) {
    Eigen::Vector4d q = controlled[c].coeffs();
    if (q.dot(reference_[c]) < 0) q = -q;
    p += basis_.middleCols<4>(4 * c) * (q - mean_.segment<4>(4 * c));
  }
  return p;
}

int PoseSpaceDelaunay::locate(const Eigen::Vector2d& p, std::array<int, 3>& samples,
                              std::array<double, 3>& weights) const {
  // Inside: the triangle whose smallest barycentric coordinate is largest (robust on shared edges).
  int best = -1;
  double best_min = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_l;
  for (size_t t = 0; t < to_bary_.size(); ++t) {
    const Eigen::Vector2d l12 = to_bary_[t] * (p - origin_[t]);
    const Eigen::Vector3d l(1.0 - l12.x() - l12.y(), l12.x(), l12.y());
    const double m = l.minCoeff();
    if (m > best_min) best_min = m, best = static_cast<int>(t), best_l = l;
  }
  if (best >= 0 && best_min >= -1e-12) {
    for (int k = 0; k < 3; ++k) samples[k] = tri_.triangles[best][k], weights[k] = std::max(0.0, best_l[k]);
    const double sum = weights[0] + weights[1] + weights[2];
    for (double& w : weights) w /= sum;
    return 3;
  }
  // Outside (or a 1D set): the nearest point on the hull edges (segments along the line).
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& e : tri_.hull) {
    const Eigen::Vector2d a = tri_.points[e[0]], ab = tri_.points[e[1]] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - p).squaredNorm();
    if (d < best_d) best_d = d, samples[0] = e[0], samples[1] = e[1], weights[0] = 1.0 - t, weights[1] = t;
  }
  if (best_d < std::numeric_limits<double>::infinity()) return 2;
  return 0;  // dimension 0
}

void PoseSpaceDelaunay::query(std::span<const Eigen::Quaterniond> controlled,
                              std::span<Eigen::Quaterniond> local_out) const {
  std::fill(weights_.begin(), weights_.end(), 0.0);
  if (blend_.sample_count == 0) {
    blend_rotations(blend_, weights_, controlled, local_out);
    return;
  }
  std::array<int, 3> s{};
  std::array<double, 3> w{};
  const int n = locate(project(controlled), s, w);
  if (n == 0) {
    const double each = 1.0 / static_cast<double>(distinct_.size());
    for (int k : distinct_) weights_[k] = each;
    blend_rotations(blend_, weights_, controlled, local_out);
    return;
  }
  for (int k = 0; k < n; ++k) weights_[s[k]] += w[k];
  blend_rotations_sparse(blend_, std::span<const int>(s.data(), n), std::span<const double>(w.data(), n),
                         controlled, local_out);
}

}  // namespace tangible
