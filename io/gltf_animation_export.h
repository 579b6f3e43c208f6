// export_gltf_with_takes: writes the character's ORIGINAL glTF content (meshes, materials, textures, existing
// animations, extensions: its JSON passed through as read by io/gltf_document) with each recorded take added
// as a named glTF animation. .glb (one BIN chunk: all buffers merged into buffer 0, every image moved into
// it) or .gltf (one self-contained file, buffer as a data URI), chosen by the output extension; written by
// the one writer (gltf_write.h).
//
// What the importer repaired is written repaired (gltf_repair.h: skin weights renormalised, an invalid
// skin.skeleton fixed, non-unit node rotations normalised), so the output passes the Khronos validator even
// when the source file does not; AnimationExportReport::repairs lists each repair.
//
// Each take becomes one animation: a rotation channel for every joint keyed in it and a translation channel
// for every skeleton root (the user's root placement), each channel at its own keys (the keys that hold it:
// full keys hold every channel, channel keys their own, core/live/recorder.h) with its own input accessor
// (shared by channels keyed at the same times), and a weights channel for every morph group (the node that
// instances the group's mesh) when the take holds morph weights. Rotations are converted from the skeleton's local frame to
// the node's own frame (undoing folded non-joint nodes), normalised and sign-aligned key to key;
// interpolation is always LINEAR. Optional keyframe reduction, per channel, drops keys that linear
// interpolation between the channel's kept keys reproduces within a stated tolerance; the achieved maximum
// error is reported. The take's gaps go to the animation's extras.tangible_gaps ([{start, end, parts}],
// seconds from the take's start and the silent parts' plan labels).
#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/live/recorder.h"
#include "core/rig/rig.h"

namespace tangible::io {

struct AnimationExportOptions {
  // Keyframe reduction. 0 (default): every recorded key is written. > 0: per channel, a key is dropped
  // when slerp between the kept neighbours stays within this many degrees of it, for all dropped keys.
  double reduction_tolerance_degrees = 0.0;
  // Root translations under reduction: allowed error as a fraction of the skeleton's bind diagonal.
  double reduction_translation_fraction = 1e-4;
  // Morph weights under reduction: allowed error of every weight (weights span [0, 1]).
  double reduction_weight_tolerance = 0.002;
  std::string generator = "Tangible";  // asset.generator of the written file
};

struct AnimationExportReport {
  std::vector<std::string> animation_names;  // names used for the takes (made unique against existing ones)
  int original_animations = 0;               // animations kept from the original file
  long long keys_recorded = 0;               // channel keys before reduction, all takes
  long long keys_written = 0;                // channel keys in the file
  double max_rotation_error_degrees = 0.0;   // largest error reduction introduced (0 without reduction)
  std::vector<std::string> repairs;          // what was fixed in the original content, one line each
  // The source's compression, decoded and written uncompressed, e.g. "written uncompressed: the source's
  // KHR_draco_mesh_compression (1 primitive) was decoded"; empty for an uncompressed source.
  std::string decompressed;
};

// Inputs:  rig       the character; its file (rig.source_path, .glb or .gltf) is the content written out,
//                    or, when source_path is empty, the rig as io/gltf_export writes it
//          takes     takes recorded against rig.skeleton (#J rotations, #roots translations per key)
//          out_path  .glb, .gltf or .vrm (binary; a VRM character's extensions pass through, so it stays a VRM)
// Errors name the file and element: "out.glb: take 'walk' key 3: 12 rotations, the skeleton has 40 joints".
Result<AnimationExportReport> export_gltf_with_takes(const Rig& rig, const std::vector<Take>& takes,
                                                     const std::string& out_path,
                                                     const AnimationExportOptions& options = {});

}  // namespace tangible::io
