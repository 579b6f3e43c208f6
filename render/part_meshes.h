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

// Primitives (exposed for tests and overlays).
PartMesh cylinder_x(float x0, float x1, float radius, PartTone tone, int segments = 28);  // capped, axis +x
PartMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, PartTone tone);
PartMesh sphere_mesh(float radius, PartTone tone, int segments = 24);
// Seven-segment digit 0..9 in the xy plane (reading upright along +y), `height` mm tall, raised `depth`
// along +z from z = 0, centred on the origin.
PartMesh digit_mesh(int digit, float height, float depth, PartTone tone);

}  // namespace tangible::render
