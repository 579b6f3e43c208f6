#include "core/device/kit.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/rig/transform.h"

namespace tangible {

bool JointType::unrestricted() const {
  for (int i = 0; i < 4; ++i)
    if (!has_angle[i] || min_angle[i] > -kEndless || max_angle[i] < kEndless) return false;
  return true;
}

Status check_joint_type(const JointType& type, const std::string& what) {
  static const char* const kNames[4] = {"twist1", "bend_a", "bend_b", "twist2"};
  bool any = false;
  for (int i = 0; i < 4; ++i) {
    if (!type.has_angle[i]) continue;
    any = true;
    const double lo = type.min_angle[i], hi = type.max_angle[i];
    if (std::isnan(lo) || std::isnan(hi) || lo > 0.0 || hi < 0.0) {
      char range[96];
      std::snprintf(range, sizeof range, "[%g, %g]", lo * 180.0 / std::numbers::pi, hi * 180.0 / std::numbers::pi);
      return Error{what + ": " + kNames[i] + ": end stops " + range + " degrees: expected min <= 0 <= max"};
    }
  }
  if (!any) return Error{what + ": has no angle (twist1, bend_a, bend_b, twist2)"};
  return {};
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
