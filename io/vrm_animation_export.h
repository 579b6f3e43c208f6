// export_vrm_animation: a take as a VRM Animation file (.vrma; vrm-c/vrm-specification,
// specification/VRMC_vrm_animation-1.0): binary glTF holding only a node hierarchy of the character's human
// bones, the root extension VRMC_vrm_animation {specVersion "1.0", humanoid.humanBones: bone -> node} and
// one animation (the take): a rotation channel per human bone (eyes excepted, the spec gives them to
// lookAt) and a translation channel on the hips; and, when the take drives blend shapes, the VRM
// expressions that are one blend shape each (read again from rig.source_path; a VRM 0.x preset under its
// VRM 1.0 name: "a" -> "aa", "joy" -> "happy") whose value leaves 0: a node each under
// VRMC_vrm_animation.expressions.{preset,custom}.NAME.node, the value (blend shape weight / bind weight,
// clamped to [0, 1]) keyed as the node's translation.x, as the spec defines.
//
// The normalized humanoid space: every node of the file has the identity rotation at rest and sits at its
// bone's rest position (relative to the nearest mapped ancestor bone), in VRM 1.0's frame (+Y up, the
// avatar facing +Z; a VRM 0.x character, which faces -Z, is turned 180 degrees about +Y). A bone's keyed
// rotation is its world rotation relative to the character's rest (node default TRS), expressed relative
// to its parent bone's: with D(b) = W(b) * W_rest(b)^-1 (world rotations), local(b) = D(parent)^-1 * D(b).
// A runtime that retargets the normalized pose (three-vrm) thus gives every mapped bone its recorded world
// rotation again. The hips' translation is its world position (same frame), so the rest hips height is
// the character's own. Keys are the take's key times; rotations sign-aligned key to key; LINEAR. With a
// reduction tolerance each channel keeps only the keys that linear interpolation cannot reproduce
// (io/keyframe_reduction.h; the same rule as io/gltf_animation_export.h), with its own key times.
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/live/recorder.h"
#include "core/rig/rig.h"

namespace tangible::io {

struct VrmAnimationExportOptions {
  double reduction_tolerance_degrees = 0.0;      // 0: every key written; > 0: slerp error allowed per key
  double reduction_translation_fraction = 1e-4;  // the hips' translation: error allowed / bind diagonal
  std::string generator = "Tangible";            // asset.generator
};

struct VrmAnimationExportReport {
  int bones = 0;                            // human bones written (nodes of the humanoid map)
  int keys = 0;                             // key times of the take (before reduction)
  int channels = 0;                         // a rotation channel per bone, the hips' translation and
                                            // one translation channel per expression written
  int expressions = 0;                      // expressions the take drives, written (VRMC_vrm_animation
                                            // expressions: the value as its node's translation.x)
  long long keys_written = 0;               // channel keys written, all channels
  double max_rotation_error_degrees = 0.0;  // largest error reduction introduced (0 without reduction)
};

// Inputs:  rig       a humanoid (rig.humanoid.is_humanoid(), from its VRM file or recognised by names)
//          take      recorded against rig.skeleton (#J rotations, #roots translations per key)
//          out_path  .vrma
// Errors name the file: "take.vrma: the character is not a humanoid (no VRM humanoid map)".
Result<VrmAnimationExportReport> export_vrm_animation(const Rig& rig, const Take& take,
                                                      const std::string& out_path,
                                                      const VrmAnimationExportOptions& options = {});

}  // namespace tangible::io
