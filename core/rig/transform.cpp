#include "core/rig/transform.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace tangible {

Eigen::Matrix4d Trs::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = rotation.normalized().toRotationMatrix() * scale.asDiagonal();
  m.block<3, 1>(0, 3) = translation;
  return m;
}

Trs decompose(const Eigen::Matrix4d& m, double* shear_residual) {
  Trs out;
  out.translation = m.block<3, 1>(0, 3);
  const Eigen::Matrix3d a = m.block<3, 3>(0, 0);
  // Column norms give the scale of T*R*S exactly when the matrix has no shear; the polar factor gives the
  // closest rotation otherwise.
  Eigen::Vector3d s(a.col(0).norm(), a.col(1).norm(), a.col(2).norm());
  if (a.determinant() < 0) s.x() = -s.x();
  Eigen::Matrix3d r = a;
  for (int i = 0; i < 3; ++i) r.col(i) /= (s[i] != 0 ? s[i] : 1.0);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rot = svd.matrixU() * svd.matrixV().transpose();
  if (rot.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) = -u.col(2);
    rot = u * svd.matrixV().transpose();
  }
  out.rotation = Eigen::Quaterniond(rot).normalized();
  out.scale = s;
  if (shear_residual) *shear_residual = (out.matrix() - m).cwiseAbs().maxCoeff();
  return out;
}

double quat_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // 2 atan2(|imag(a^-1 b)|, |real|) is stable near 0 and pi, unlike acos of the dot product.
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

Eigen::Quaterniond quat_align(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference) {
  return q.coeffs().dot(reference.coeffs()) < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d k;
  k << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return k;
}

Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Vector3d rotation_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

Eigen::Quaterniond from_two_vectors(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b);
}

Eigen::Quaternionf from_two_vectors(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return Eigen::Quaternionf::FromTwoVectors(a, b);
}

}  // namespace tangible
