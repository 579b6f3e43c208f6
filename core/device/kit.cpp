#include "core/device/kit.h"

#include <numbers>

#include "core/rig/transform.h"

namespace tangible {

bool JointType::unrestricted() const {
  for (int i = 0; i < 4; ++i)
    if (!has_angle[i] || min_angle[i] > -kEndless || max_angle[i] < kEndless) return false;
  return true;
}

Eigen::Quaterniond outlet_rotation(const SplitterType& type, int outlet) {
  const Eigen::Vector3d d = type.outlet_directions.at(outlet).normalized();
  Eigen::Quaterniond align;
  if (d.dot(Eigen::Vector3d::UnitX()) < -1.0 + 1e-12) {
    align = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()));  // +x -> -x
  } else {
    align = from_two_vectors(Eigen::Vector3d::UnitX(), d);
  }
  const double twist =
      outlet < static_cast<int>(type.outlet_twists.size()) ? type.outlet_twists[outlet] : 0.0;
  return (align * Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitX())).normalized();
}

}  // namespace tangible
