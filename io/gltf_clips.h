// import_gltf_clips: the animation stage of the importer (internal to io/). Every glTF animation becomes
// a Clip (unnamed ones "clip<N>", N = the animation's index); translation/rotation/scale channels on joints
// become tracks; "weights" channels on a mesh node with a MorphGroup (rig.mesh.morphs, from the mesh stage)
// become weight tracks; channels on other nodes are reported in the notes and ignored, except that in morph
// mode (rig.report.morph_only) a weights channel on a node without morph targets is an error. Every
// sampler's key times count as keyframes of the clip.
#pragma once

#include "core/rig/rig.h"
#include "io/gltf_document.h"
#include "io/gltf_skeleton.h"

namespace tangible::io {

// Needs rig.skeleton and frames from import_gltf_skeleton and rig.mesh.morphs from import_gltf_meshes; fills rig.clips and notes in rig.report.
Status import_gltf_clips(const GltfDocument& doc, const GltfRigFrames& frames, Rig& rig);

}  // namespace tangible::io
