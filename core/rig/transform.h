// Trs: a local transform as translation, rotation, scale (glTF's node TRS; matrix = T * R * S).
// Units are the file's own (glTF: metres); frames are given wherever a Trs is stored.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tangible {

struct Trs {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();

  // 4x4 affine matrix T * R * S.
  Eigen::Matrix4d matrix() const;
};

// Decomposes an affine 4x4 matrix into T, R, S (polar decomposition; a negative determinant goes on the
// x scale). Returns the part that T * R * S cannot hold (shear), as the max-abs difference of the
// reconstructed matrix, in *shear_residual when given.
Trs decompose(const Eigen::Matrix4d& m, double* shear_residual = nullptr);

// Rotation angle between two unit quaternions in radians, ignoring the sign (q and -q are equal).
double quat_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// q or -q, whichever has a non-negative dot product with `reference` (for blending and keyframes).
// A quaternion that can be normalised into a rotation: finite, and not (near) zero length.
inline bool usable_rotation(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && q.coeffs().norm() > 1e-9;
}

Eigen::Quaterniond quat_align(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference);

// Exponential map: rotation by |w| radians about w / |w| (w in radians, any frame).
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w);

// Logarithm map of a unit quaternion: the rotation vector (axis times angle, radians, in [0, pi] about the
// shorter way: q and -q give the same vector), the inverse of rotation_exp.
Eigen::Vector3d rotation_log(const Eigen::Quaterniond& q);

// Skew-symmetric cross-product matrix [w]x, so that [w]x v = w x v.
Eigen::Matrix3d skew(const Eigen::Vector3d& w);

// Exactly Eigen's Quaternion::FromTwoVectors(a, b) (a rotation taking direction a to direction b), compiled
// once here: its SVD (used for opposite directions) costs about 12 s of compile time at -O3 in every file
// that instantiates it. For a well-defined choice at opposite directions use shortest_rotation
// (bone_frames.h).
Eigen::Quaterniond from_two_vectors(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
Eigen::Quaternionf from_two_vectors(const Eigen::Vector3f& a, const Eigen::Vector3f& b);

}  // namespace tangible
