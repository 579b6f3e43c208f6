// Blend shapes tab (issue 18): the character's morph targets, on their own step, shown only when the
// character has some. From top to bottom:
//   - what the character has ("12 blend shapes on 2 meshes"; a morph-only character says that there is
//     nothing to reduce and that this tab is where it is driven);
//   - Weights: one slider per morph channel showing the weight on screen; moving one holds that channel at
//     the slider's weight (a virtual slider: the face changes at once) until "Release" (or Release all);
//   - Mapping: the table of core/device/morph_mapping.h, one row per (source, angle, channel) with the angles
//     for weight 0 and weight 1 in degrees; Add row / x removes; the sources' angles now;
//   - Sliders: for every slider source of the mapping, its four angles (a virtual joint);
//   - Proposal: "Propose from clips" fits the rows of a source the user picks (a skeleton joint, a plan joint part or a
//     slider) to the clips that animate weights, and shows the fit's RMS error;
//   - Save project (the mapping is saved in the project file).
// The weights themselves are computed every frame by Workspace::blend_shapes whatever tab is shown.
//
// Script hooks: values blend.channels, blend.names (text, one a line), blend.weights, blend.pinned,
// blend.rows, blend.sources, blend.source_angles (degrees, 4 per source), blend.mapping_error,
// blend.morph_only, blend.unsaved, blend.fit_rms, blend.fit_max, blend.fit_samples, blend.fit_fitted,
// blend.message; points "blend.weight C" (the centre of channel C's slider) and "blend.weight C width" is
// published as a value (pixels); actions blend.weight C W, blend.release [C], blend.slider I ANGLE DEGREES,
// blend.add_row, blend.remove_row R, blend.propose KIND INDEX ("pose joint" 3, "slider" 0, "plan joint" 2).
#pragma once

#include "app/gui/workspace.h"

namespace tangible::app {

struct BlendShapesPanelState {
  int propose_kind = 0;  // 0 a skeleton joint, 1 a plan joint part, 2 a slider
  int propose_joint = -1;  // skeleton joint; -1: pick one (the head, else the root) on first draw
  int propose_part = -1;   // plan part; -1: the first joint part
  std::string message;     // last action's outcome
  const Rig* built_rig = nullptr;
};

// Whether the tab has anything to show (the character has morph channels).
bool blend_shapes_tab_wanted(const Workspace& ws);
void draw_blend_shapes_panel(BlendShapesPanelState& state, Workspace& ws);

}  // namespace tangible::app
