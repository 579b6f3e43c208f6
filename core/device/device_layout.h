// device_layout: where every part of an assembled device sits, in millimetres, in the device's own frame
// (the base part's inlet at the origin, its axis along +x unless `base` turns it).
//
// Part geometry (original-system.md): a joint is twist ring 1, a Cardan cross with two bend hinges
// (pivot 34.6 mm from the inlet), twist ring 2, and its outlet 31.6 mm past the pivot; a splitter's
// centre is 19 mm from its inlet and each outlet 21.5 mm from the centre along the outlet direction.
// Frames follow core/device/plan.h: a joint's outlet turns by its R, a splitter's frame is the frame of the
// outlet it plugs into times `orientation`, and outlet k of a splitter adds outlet_rotation(type, k).
// Phantom splitters have no size: the part below one plugs where the phantom's parent outlet is.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/StdVector>
#include <vector>

#include "core/common/result.h"
#include "core/device/joint_angles.h"
#include "core/device/plan.h"

namespace tangible {

struct PartDimensions {
  double joint_inlet_to_pivot = 34.6;       // mm
  double joint_pivot_to_outlet = 31.6;      // mm
  double splitter_inlet_to_centre = 19.0;   // mm
  double splitter_centre_to_outlet = 21.5;  // mm
};

// Joints are drawn with the angles joint_angles_with_twist1(R, 0) (core/device/joint_angles.h): twist ring 1
// at zero, the whole twist on ring 2, which is also what the assembly steps ask the user to set. A joint
// type without ring 2 (the DIY joint, kit.h) turns ring 1 instead: joint_angles_without_twist2(R).
JointAngles drawn_joint_angles(const Eigen::Quaterniond& R, const JointType& type = {});

using IsometryVector = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

struct PartPlacement {
  // All transforms map part-local millimetres to device millimetres.
  Eigen::Isometry3d inlet = Eigen::Isometry3d::Identity();  // part frame at its inlet, axis +x
  // Joints: the three moving pieces. inlet_half = inlet * Rx(twist1); cross = at the pivot, turned by
  // Rx(twist1) Rz(bend_a); outlet_half = at the pivot, turned by Rx(twist1) Rz(bend_a) Ry(bend_b).
  // Splitters: all three equal `inlet`.
  Eigen::Isometry3d inlet_half = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d cross = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d outlet_half = Eigen::Isometry3d::Identity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // joints: bend pivot; splitters: hub centre
  IsometryVector outlets;  // frame at each outlet (joints and phantoms: 1), axis +x pointing out
  JointAngles angles;      // joints: the angles drawn (from the rotation used)
};

struct DeviceLayout {
  std::vector<PartPlacement> parts;  // #parts of the plan (phantoms included, with zero size)
  Eigen::AlignedBox3d bounds;        // of inlets, centres and outlets of the physical parts, mm
};

// Places every part. `plan` obeys validate_plan (core/device/plan.h; io::read_plan and the reduction
// guarantee it). `rotations`: #parts joint rotations R (identity for splitters), or empty for the rest
// configuration (each joint at its rest_rotation); any other count is an error. `base`: the base part's
// inlet frame.
Result<DeviceLayout> device_layout(const Plan& plan, const std::vector<Eigen::Quaterniond>& rotations = {},
                                   const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity(),
                                   const PartDimensions& dims = {});

}  // namespace tangible
