// Kit: the physical parts a user has: a number of joints and a number of splitters of each type.
// Frames: a part's frame has its inlet-to-outlet axis along +x. Splitter outlets are given in the
// splitter's inlet frame.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tangible {

struct SplitterType {
  std::string name;  // "5-way", "Y", "H"
  int count = 0;     // how many the kit holds
  std::vector<Eigen::Vector3d> outlet_directions;  // unit vectors, splitter inlet frame
  std::vector<double> outlet_twists;               // radians about each outlet direction (same size)
};

struct Kit {
  std::string name;
  int joints = 0;
  std::vector<SplitterType> splitters;
};

// Rotation of outlet `outlet` of `type` in the splitter's frame: the shortest rotation taking +x to the
// outlet direction, then the outlet's twist about its own axis: R = Rmin(+x -> d) * Rx(twist).
// A child part plugged into this outlet has frame F_splitter * R.
Eigen::Quaterniond outlet_rotation(const SplitterType& type, int outlet);

}  // namespace tangible
