// creature_rig: turns a Creature design into a core Rig: skeleton (identity bind rotations), the meshed
// and skinned body plus membranes, one MeshPart per material, the blend shapes (Creature::morphs) as one
// MorphGroup over every vertex, and the clips sampled at their keys (with a weight track when a clip sets
// any weight).
#pragma once

#include "core/rig/rig.h"
#include "creature.h"

namespace tangible::gen {

struct RigStats {
  int meshed_triangles = 0;  // body as meshed, before decimation
  int body_triangles = 0, membrane_triangles = 0;
  double signed_volume = 0;  // m^3, positive when the triangles face outward
};

Rig creature_rig(const Creature& creature, RigStats* stats = nullptr);

}  // namespace tangible::gen
