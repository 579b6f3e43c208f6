// Kit: the physical parts a user has: a number of joints and a number of splitters of each type.
// Frames: a part's frame has its inlet-to-outlet axis along +x. Splitter outlets are given in the
// splitter's inlet frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible {

struct SplitterType {
  std::string name;                                // "5-way", "Y", "H"
  int count = 0;                                   // how many the kit holds
  std::vector<Eigen::Vector3d> outlet_directions;  // unit vectors, splitter inlet frame
  std::vector<double> outlet_twists;               // radians about each outlet direction (same size)
};

// What the joint parts of a kit can do, in the angles of joint_angles.h (twist1, bend a, bend b, twist2).
// The paper's joint senses all four, endlessly. A DIY joint may lack an angle (held at 0) or have end
// stops (a potentiometer, a cable that winds up): the reduction and the retargeting keep its rotations
// reachable (joint_limits.h).
struct JointType {
  static constexpr double kEndless = std::numeric_limits<double>::infinity();
  std::array<bool, 4> has_angle{true, true, true, true};  // false: that angle is always 0
  std::array<double, 4> min_angle{-kEndless, -kEndless, -kEndless, -kEndless};  // radians
  std::array<double, 4> max_angle{kEndless, kEndless, kEndless, kEndless};      // radians
  // Whether every rotation is reachable with the paper's four endless angles (no projection needed).
  bool unrestricted() const;
};

// Errors (prefixed with `what`, e.g. "kit diy: joint"): no angle at all; an end stop that is NaN, or a
// range that leaves out 0 (every part's zero pose must be reachable: min <= 0 <= max).
Status check_joint_type(const JointType& type, const std::string& what);

// The link of the kit's parts: a UART speed the parts' clock reaches exactly (230400 baud from the
// STM32F051's 8 MHz; 250000 from a 16 MHz AVR).
inline constexpr int kPaperLinkBaud = 230400;

struct Kit {
  std::string name;
  int joints = 0;
  std::vector<SplitterType> splitters;
  JointType joint;                 // the same for every joint part of the kit
  int link_baud = kPaperLinkBaud;  // serial speed the host opens the base part's port at
  // The bodies are printed by the maker (`tangible parts` writes them: docs/hardware-diy.md), not the
  // paper's moulded parts: the booklet then says which STL files to print for which part.
  bool printed_housings = false;
};

// Rotation of outlet `outlet` of `type` in the splitter's frame: the shortest rotation taking +x to the
// outlet direction, then the outlet's twist about its own axis: R = Rmin(+x -> d) * Rx(twist).
// A child part plugged into this outlet has frame F_splitter * R.
Eigen::Quaterniond outlet_rotation(const SplitterType& type, int outlet);

}  // namespace tangible
