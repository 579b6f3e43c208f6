// A rotation about a coordinate axis, for building test poses.
#pragma once

#include <Eigen/Geometry>

namespace tangible::test {

// Rotation by `radians` about +Z (right-handed).
inline Eigen::Quaterniond about_z(double radians) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()));
}

}  // namespace tangible::test
