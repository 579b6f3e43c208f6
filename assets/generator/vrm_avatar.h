// The VRM test avatars: the demo dancer without clips, with two expression blend shapes on the face, written
// as a VRM 1.0 file (extensions.VRMC_vrm, facing +Z) and as a VRM 0.x file (extensions.VRM, turned to face
// -Z as VRM 0.x avatars do): meta, the humanoid map of all 22 joints and expressions ("aa", "happy").
// For testing what issue 26 asks of VRM avatars (they ship without clips by design).
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/rig/rig.h"
#include "creature.h"
#include "io/gltf_export.h"

namespace tangible::gen {

// The dancer without clips, with the blend shapes "mouth open" and "smile".
Creature make_vrm_dancer();

// Writes `rig` (creature_rig(make_vrm_dancer())) to `path` (.vrm, binary glTF) as VRM 1.0 (vrm0 = false) or
// VRM 0.x (vrm0 = true; the rig is turned 180 degrees about +Y first).
Status write_vrm_avatar(const Rig& rig, bool vrm0, const std::string& path, const io::ExportOptions& options);

}  // namespace tangible::gen
