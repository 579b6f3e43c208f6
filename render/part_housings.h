// part_housings: printable bodies of the DIY parts (docs/hardware-diy.md, "Printing the parts"), as closed
// triangle surfaces in millimetres, in the frames of render/part_meshes.h and core/device/device_layout.h:
//   joint_inlet_cap   (inlet frame): the inlet socket, x in [0, 4], which turns against the rest of the joint
//                      (twist 1); the twist magnet sits in its +x face, on the axis.
//   joint_inlet_half  (inlet frame): the board bay (board slid in from +y, standing across the axis), the
//                      twist sensor in its -x face (facing the cap's magnet), and the fork of bend hinge A
//                      (pins along z through the pivot at x = joint_inlet_to_pivot), its sensor in the +z cheek.
//   joint_cross       (pivot frame): the Cardan cross; the magnets of hinge A (+z arm) and hinge B (+y arm).
//   joint_outlet_half (pivot frame): the fork of hinge B (pins along y), its sensor in the +y cheek, and the
//                      outlet plug ending at x = joint_pivot_to_outlet.
//   splitter_<name>   (inlet frame): socket at x = 0, hub at x = splitter_inlet_to_centre, one arm per kit
//                      outlet ending splitter_centre_to_outlet past the hub along the kit's direction, and the
//                      board bay under the hub on a side that no outlet points to.
// So the parts keep the kit geometry (pivot, outlet and hub distances, outlet axes) a plan was made with;
// their bodies are wider than the paper's (the board is 54 x 38 mm).
//
// Each body is a solid (a union of boxes, cylinders and spheres minus the pockets, a true boolean difference)
// turned into a surface by marching tetrahedra on a grid of `cell_mm`: every edge is shared by exactly two
// triangles, run in opposite directions, faces counter-clockwise seen from outside. Plane faces aligned with
// the part's axes are exact (pocket sizes to float precision); curved faces are within about cell^2 / (8 r).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/result.h"
#include "core/device/device_layout.h"
#include "core/device/kit.h"
#include "render/part_meshes.h"

namespace tangible::render {

// Pocket sizes, mm: the datasheet size of what goes in plus printing clearance (the table in
// docs/hardware-diy.md lists both). Box pockets: width x height x depth in the pocket's frame.
struct HousingFits {
  // Mega 2560 Pro (Embed): 38 x 54 mm board, 12 mm tall with the USB socket; +0.4 mm. Depth is the
  // 54 mm length (the board slides in), the other two its thickness and width.
  static constexpr double kBoardThickness = 12.4, kBoardWidth = 38.4, kBoardLength = 54.4;
  // AS5600 module: 23 x 23 mm PCB, 1.6 mm thick; +0.4 mm. The chip side faces out of the pocket, to the
  // magnet; the chip (SOIC-8, 1.35 to 1.75 mm tall) stands kSensorChipHeight proud of the PCB, in its middle.
  static constexpr double kSensorSide = 23.4, kSensorDepth = 2.0;
  static constexpr double kSensorPcb = 1.6, kSensorChipHeight = 1.5;
  // Diametric magnet 6 mm x 2.5 mm; +0.2 mm diameter. The pocket is 0.6 mm deeper than the magnet (glued on
  // its floor), so that the magnet's face sits 1.5 mm from the chip's: the middle of the 1.0 to 2.0 mm the
  // documentation asks for (the AS5600 reads from 0.5 to 3 mm).
  static constexpr double kMagnetDiameter = 6.2, kMagnetThickness = 2.5, kMagnetDepth = 3.1;
};

struct HousingPocket {
  std::string name;       // "board", "sensor twist1", "magnet bend_a", ...
  bool cylinder = false;  // a round pocket (the magnets), else a box
  // Piece frame, mm: origin at the centre of the pocket's floor, +z out through the opening.
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: along x, y, z (depth); cylinder: diameter, diameter, depth
};

struct HousingPiece {
  std::string name;  // file stem, [A-Za-z0-9_-] only: "joint_cross", "splitter_Y"
  PartMesh mesh;     // closed surface, piece frame (above), mm
  std::vector<HousingPocket> pockets;
};

// The four pieces of a DIY joint (cap, inlet half, cross, outlet half).
std::vector<HousingPiece> joint_housings(const PartDimensions& dims = {}, double cell_mm = 0.5);

// One splitter type's body. Errors, naming the type: no outlets, a direction not of unit length or pointing
// back into the inlet, sizes of directions and twists differing, or no side of the hub left for the board
// (the board bay needs a side n, perpendicular to the axis, with every outlet direction d . n <= 0).
Result<HousingPiece> splitter_housing(const SplitterType& type, const PartDimensions& dims = {},
                                      double cell_mm = 0.5);

}  // namespace tangible::render
