#include "core/device/device_layout.h"

#include <cmath>
#include <string>

#include "core/device/joint_limits.h"

namespace tangible {
namespace {

Eigen::Isometry3d rotation_about_origin(const Eigen::Quaterniond& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

Eigen::Isometry3d translation_x(double mm) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(mm, 0, 0);
  return t;
}

}  // namespace

JointAngles drawn_joint_angles(const Eigen::Quaterniond& R, const JointType& type) {
  if (type.has_angle[0] && !type.has_angle[3]) return joint_angles_without_twist2(R);
  return joint_angles_with_twist1(R, 0.0);
}

Result<DeviceLayout> device_layout(const Plan& plan, const std::vector<Eigen::Quaterniond>& rotations,
                                   const Eigen::Isometry3d& base, const PartDimensions& dims) {
  const int n = static_cast<int>(plan.parts.size());
  if (!rotations.empty() && static_cast<int>(rotations.size()) != n)
    return Error{"device_layout: " + std::to_string(rotations.size()) + " rotations for " +
                 std::to_string(n) + " parts"};
  DeviceLayout layout;
  layout.parts.resize(n);
  for (int i = 0; i < n; ++i) {
    const PlanPart& p = plan.parts[i];
    PartPlacement& place = layout.parts[i];
    const Eigen::Isometry3d plug = p.parent < 0 ? base : layout.parts[p.parent].outlets[p.parent_outlet];
    if (p.kind == PartKind::kJoint) {
      const Eigen::Quaterniond R = rotations.empty() ? p.rest_rotation : rotations[i];
      place.angles = drawn_joint_angles(R, plan.kit.joint);
      const JointAngles& a = place.angles;
      place.inlet = plug;
      place.inlet_half = plug * Eigen::AngleAxisd(a.twist1, Eigen::Vector3d::UnitX());
      const Eigen::Isometry3d pivot = place.inlet_half * translation_x(dims.joint_inlet_to_pivot);
      place.cross = pivot * Eigen::AngleAxisd(a.bend_a, Eigen::Vector3d::UnitZ());
      place.outlet_half = place.cross * Eigen::AngleAxisd(a.bend_b, Eigen::Vector3d::UnitY());
      place.centre = pivot.translation();
      // The outlet uses R itself (not the re-composed angles) so the frame chain is exactly plan.h's.
      Eigen::Isometry3d out = plug * rotation_about_origin(R);
      out.translation() = place.outlet_half * Eigen::Vector3d(dims.joint_pivot_to_outlet, 0, 0);
      place.outlets.push_back(out);
    } else {
      place.inlet = plug * rotation_about_origin(p.orientation);
      place.inlet_half = place.cross = place.outlet_half = place.inlet;
      if (p.phantom) {
        place.centre = place.inlet.translation();
        place.outlets.push_back(place.inlet);
      } else {
        const SplitterType& type = plan.kit.splitters[p.splitter_type];
        const Eigen::Isometry3d centre = place.inlet * translation_x(dims.splitter_inlet_to_centre);
        place.centre = centre.translation();
        for (int k = 0; k < static_cast<int>(type.outlet_directions.size()); ++k) {
          Eigen::Isometry3d out = place.inlet * rotation_about_origin(outlet_rotation(type, k));
          out.translation() =
              centre * (type.outlet_directions[k].normalized() * dims.splitter_centre_to_outlet);
          place.outlets.push_back(out);
        }
      }
    }
    if (!p.phantom) {
      layout.bounds.extend(place.inlet.translation());
      layout.bounds.extend(place.centre);
      for (const Eigen::Isometry3d& o : place.outlets) layout.bounds.extend(o.translation());
    }
  }
  return layout;
}

}  // namespace tangible
