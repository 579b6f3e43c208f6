#include "core/pose_space/rotation_blend.h"

#include <cassert>

namespace tangible {

Result<RotationBlend> make_rotation_blend(const PoseSpaceSamples& samples) {
  if (Status s = validate(samples); !s) return Error{s.error()};
  RotationBlend b;
  b.joint_count = samples.joint_count;
  b.controlled = samples.controlled;
  b.rest.resize(samples.joint_count);
  for (int j = 0; j < samples.joint_count; ++j) b.rest[j] = samples.rest[j].normalized();
  std::vector<uint8_t> is_controlled(samples.joint_count, 0);
  for (int c : samples.controlled) is_controlled[c] = 1;
  for (int j = 0; j < samples.joint_count; ++j) {
    if (is_controlled[j]) continue;
    if (samples.fill.empty() || samples.fill[j])
      b.filled.push_back(j);
    else
      b.fixed.push_back(j);
  }
  const int S = samples.sample_count();
  b.sample_count = S;
  b.values.resize(4, static_cast<Eigen::Index>(b.filled.size()) * S);
  Eigen::Matrix4Xd q(4, S);
  for (size_t u = 0; u < b.filled.size(); ++u) {
    const int j = b.filled[u];
    for (int s = 0; s < S; ++s) q.col(s) = samples.values[s][j].normalized().coeffs();
    const Eigen::Vector4d reference = rotation_blend_reference(q);
    for (int s = 0; s < S; ++s)
      b.values.col(static_cast<Eigen::Index>(u) * S + s) =
          q.col(s).dot(reference) < 0 ? Eigen::Vector4d(-q.col(s)) : Eigen::Vector4d(q.col(s));
  }
  return b;
}

Eigen::Vector4d rotation_blend_reference(const Eigen::Ref<const Eigen::Matrix4Xd>& q, int skip) {
  const int S = static_cast<int>(q.cols());
  const int first = skip == 0 ? 1 : 0;
  if (first >= S) return Eigen::Vector4d(0, 0, 0, 1);
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  for (int s = 0; s < S; ++s) {
    if (s == skip) continue;
    mean += q.col(s).dot(q.col(first)) < 0 ? Eigen::Vector4d(-q.col(s)) : Eigen::Vector4d(q.col(s));
  }
  const double n = mean.norm();
  return n < 1e-12 ? Eigen::Vector4d(q.col(first).normalized()) : Eigen::Vector4d(mean / n);
}

namespace {

void finish(const RotationBlend& b, int u, const Eigen::Vector4d& sum, std::span<Eigen::Quaterniond> out) {
  const double n = sum.norm();
  const int j = b.filled[u];
  out[j] = n > 1e-12 ? Eigen::Quaterniond(Eigen::Vector4d(sum / n)) : b.rest[j];
}

void copy_controlled(const RotationBlend& b, std::span<const Eigen::Quaterniond> controlled,
                     std::span<Eigen::Quaterniond> out) {
  assert(controlled.size() == b.controlled.size());
  assert(static_cast<int>(out.size()) == b.joint_count);
  for (size_t k = 0; k < b.controlled.size(); ++k) out[b.controlled[k]] = controlled[k];
  for (int j : b.fixed) out[j] = b.rest[j];
}

}  // namespace

void blend_rotations(const RotationBlend& b, std::span<const double> weights,
                     std::span<const Eigen::Quaterniond> controlled, std::span<Eigen::Quaterniond> out) {
  copy_controlled(b, controlled, out);
  const int S = b.sample_count;
  assert(static_cast<int>(weights.size()) == S);
  if (S == 0) {
    for (int j : b.filled) out[j] = b.rest[j];
    return;
  }
  const Eigen::Map<const Eigen::VectorXd> w(weights.data(), S);
  for (int u = 0; u < static_cast<int>(b.filled.size()); ++u) {
    const Eigen::Vector4d sum = b.values.middleCols(static_cast<Eigen::Index>(u) * S, S) * w;
    finish(b, u, sum, out);
  }
}

void blend_rotations_sparse(const RotationBlend& b, std::span<const int> samples,
                            std::span<const double> weights, std::span<const Eigen::Quaterniond> controlled,
                            std::span<Eigen::Quaterniond> out) {
  copy_controlled(b, controlled, out);
  assert(samples.size() == weights.size());
  const int S = b.sample_count;
  for (int u = 0; u < static_cast<int>(b.filled.size()); ++u) {
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (size_t k = 0; k < samples.size(); ++k)
      sum += weights[k] * b.values.col(static_cast<Eigen::Index>(u) * S + samples[k]);
    finish(b, u, sum, out);
  }
}

double rotation_distance2(std::span<const Eigen::Quaterniond> a, std::span<const Eigen::Quaterniond> b) {
  assert(a.size() == b.size());
  // 1 - (a . b)^2 = |a|^2 |b|^2 - (a . b)^2 = sum_{i<j} (a_i b_j - a_j b_i)^2 for unit a, b (Lagrange's
  // identity). The sum of squares keeps full relative precision for small angles and is exactly 0 for
  // b = +-a, where 1 - c^2 leaves rounding noise up to 1e-15 (a distance of 3e-8 after the square root,
  // far above the RBF regulariser for repeated keys).
  double d = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const Eigen::Vector4d& p = a[k].coeffs();
    const Eigen::Vector4d& q = b[k].coeffs();
    const double m01 = p[0] * q[1] - p[1] * q[0], m02 = p[0] * q[2] - p[2] * q[0];
    const double m03 = p[0] * q[3] - p[3] * q[0], m12 = p[1] * q[2] - p[2] * q[1];
    const double m13 = p[1] * q[3] - p[3] * q[1], m23 = p[2] * q[3] - p[3] * q[2];
    d += m01 * m01 + m02 * m02 + m03 * m03 + m12 * m12 + m13 * m13 + m23 * m23;
  }
  return d;
}

}  // namespace tangible
