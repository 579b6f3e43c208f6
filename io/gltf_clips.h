// import_gltf_clips: the animation stage of the importer (internal to io/). Every glTF animation becomes
// a Clip (unnamed ones "clip<N>", N = the animation's index); translation/rotation/scale channels on joints
// become tracks; channels on other nodes and morph-weight channels are reported in the notes and ignored.
#pragma once

#include "core/rig/rig.h"
#include "io/gltf_document.h"
#include "io/gltf_skeleton.h"

namespace tangible::io {

// Needs rig.skeleton and frames from import_gltf_skeleton; fills rig.clips and notes in rig.report.
Status import_gltf_clips(const GltfDocument& doc, const GltfRigFrames& frames, Rig& rig);

}  // namespace tangible::io
