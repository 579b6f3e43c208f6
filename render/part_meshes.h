// part_meshes: procedural triangle meshes of the physical parts, to scale (millimetres), built on the CPU.
// Frames are those of core/device/device_layout.h, so a mesh drawn with the matching PartPlacement transform
// sits where the part is:
//   joint inlet half   (PartPlacement::inlet_half): inlet socket at x = 0, twist ring 1, the fork that
//                       holds bend hinge A (pins along z) around the pivot at x = joint_inlet_to_pivot;
//   joint cross        (PartPlacement::cross, origin at the pivot): arms along z (hinge A) and y (hinge B);
//   joint outlet half  (PartPlacement::outlet_half, origin at the pivot): the fork on hinge B (pins along
//                       y), twist ring 2 and the outlet plug ending at x = joint_pivot_to_outlet;
//   splitter           (PartPlacement::inlet): inlet socket at x = 0, hub at x = splitter_inlet_to_centre,
//                       one arm per outlet ending splitter_centre_to_outlet past the hub, each arm with its
//                       outlet number (1-based) as raised seven-segment digits.
// Every vertex carries a tone (what it is made of), so the renderer colours parts without more meshes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/device/device_layout.h"
#include "core/device/kit.h"

namespace tangible::render {

enum class PartTone : uint8_t {
  kBody = 0,    // the part's own colour
  kAccent = 1,  // twist rings and the cross: a darker shade of it
  kInlet = 2,   // inlet socket: dark grey
  kOutlet = 3,  // outlet plug: light metal
  kLabel = 4,   // outlet numbers: white
};

struct PartMesh {
  std::vector<Eigen::Vector3f> positions;  // #V, part frame, mm
  std::vector<Eigen::Vector3f> normals;    // #V, unit
  std::vector<PartTone> tones;             // #V
  std::vector<uint32_t> indices;           // 3 per triangle, counter-clockwise seen from outside

  int vertex_count() const { return static_cast<int>(positions.size()); }
  int triangle_count() const { return static_cast<int>(indices.size() / 3); }
  // Appends `other` moved by `transform` (a rigid motion).
  void append(const PartMesh& other, const Eigen::Isometry3f& transform = Eigen::Isometry3f::Identity());
  Eigen::AlignedBox3f bounds() const;
};

struct JointMeshes {
  PartMesh inlet_half, cross, outlet_half;
};

JointMeshes joint_meshes(const PartDimensions& dims = {});
PartMesh splitter_mesh(const SplitterType& type, const PartDimensions& dims = {});

// The PartPlacement transform a drawn joint piece moves with (core/device/device_layout.h).
enum class JointPieceFrame : uint8_t { kInlet, kInletHalf, kCross, kOutletHalf };
struct JointPiece {
  PartMesh mesh;  // piece frame, mm
  JointPieceFrame frame = JointPieceFrame::kInletHalf;
};

// Grid of the printed joint pieces as drawn, mm: 2 mm keeps a DIY joint near 10k triangles (the STL files
// use 0.5 mm, ~25 times more); plane faces stay exact, convex edges are bevelled by up to a cell.
inline constexpr double kDrawnHousingCellMm = 2.0;

// The pieces a joint of `kit` is drawn with. The paper's parts: joint_meshes (inlet half, cross, outlet
// half; the whole twist drawn on ring 2 is not seen, ring 1 turns with the inlet half). A kit with printed
// housings (Kit::printed_housings, the DIY kit): the four printed pieces of render/part_housings.h on a
// kDrawnHousingCellMm grid, flat regions merged (planar_simplified): the inlet cap stays with the parent's outlet (kInlet) and the inlet half turns
// against it by twist 1, as the DIY joint does; cross and outlet half as the paper's. Tones: the cap is the
// inlet socket, the cross accent, the outlet plug metal, the rest body; normals creased at 40 degrees.
std::vector<JointPiece> drawn_joint_pieces(const Kit& kit, const PartDimensions& dims = {});

// A closed surface with fewer triangles, none of its planes moved: a vertex is collapsed into a neighbour
// (a half-edge collapse) where the surface stays a closed manifold and every remaining face keeps its
// plane (within 0.26 degrees): so vertices inside flat faces and along straight edges go, corners and
// curved parts stay. Normals and tones of the kept vertices are kept.
PartMesh planar_simplified(const PartMesh& closed);

// `mesh` with each corner's normal the area-weighted mean of the faces around its vertex that lie within
// `crease_degrees` of the corner's own face (sharp edges stay sharp, curved faces shade smoothly), and each
// face's tone tone_of(face centroid) (empty: the tone of its first vertex). Vertices are split where corners
// disagree; positions and triangles (order and winding) are kept.
PartMesh creased(const PartMesh& mesh, float crease_degrees,
                 const std::function<PartTone(const Eigen::Vector3f&)>& tone_of = {});

// Primitives (exposed for tests and overlays).
PartMesh cylinder_x(float x0, float x1, float radius, PartTone tone, int segments = 28);  // capped, axis +x
PartMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, PartTone tone);
PartMesh sphere_mesh(float radius, PartTone tone, int segments = 24);
// Seven-segment digit 0..9 in the xy plane (reading upright along +y), `height` mm tall, raised `depth`
// along +z from z = 0, centred on the origin.
PartMesh digit_mesh(int digit, float height, float depth, PartTone tone);

}  // namespace tangible::render
