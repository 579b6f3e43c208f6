// Instructions panel: the step viewer of the assembly instructions for the workspace's plan (next,
// previous, step list, rotate the view, "show on character", Export). While the panel is drawn, the 3D
// view shows the current step: the device alone with its own orbit camera (drag in the panel's view
// slider or use the rotate buttons), or, with "show on character", the device beside the character with
// lines to the bones it drives. The panel stops drawing into the view a frame after it is no longer shown.
//
// Hooking it up (the window owns the state, e.g. in UiState, and calls this inside a tab):
//   if (ImGui::BeginTabItem("Instructions")) { draw_instructions_panel(ui.instructions, ws);
//   ImGui::EndTabItem(); }
// Needs the window's GL context current (it owns GL resources: destroy the state before the context).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "app/gui/workspace.h"
#include "core/device/assembly_steps.h"
#include "core/device/device_layout.h"
#include "render/device_renderer.h"
#include "render/orbit_camera.h"

namespace tangible::app {

class InstructionsPass;

struct InstructionsPanelState {
  int step = 0;
  bool show_on_character = false;
  float yaw = 0.7f, pitch = 0.4f;  // device-only view, radians
  float zoom = 1.0f;
  // Each new step turns the view to where its new part shows best (render::choose_step_view, from the
  // current turn and chosen_pitch); "Reset view" returns there.
  int view_for_step = -1;
  float chosen_yaw = 0.7f, chosen_pitch_of_step = 0.4f;
  float chosen_pitch = 0.4f;  // the tilt the choice starts from
  bool frame_on_character = false;  // set when "Show on character" is ticked: frame character and device once
  std::string export_dir;           // "" = <Workspace::output_folder()>/<stem>-instructions/
  std::string export_for;           // the character export_dir was chosen for
  std::string status;               // last export's outcome

  // Built from the plan when it changes (kept apart from the user's choices above).
  const Plan* plan_seen = nullptr;
  size_t plan_parts_seen = 0;
  std::string error;
  std::optional<AssemblyInstructions> steps;
  std::optional<DeviceLayout> layout;
  std::shared_ptr<InstructionsPass> pass;
  ~InstructionsPanelState();
};

void draw_instructions_panel(InstructionsPanelState& state, Workspace& ws);

// The device-alone camera of a step: every part `view` shows (the step's part pulled out of its outlet, the
// parts built before it) inside a view of `aspect` (width/height), seen from (yaw, pitch) radians; never
// closer than a 6 cm box needs.
render::OrbitCamera step_camera(const render::DeviceRenderer& device, const render::DeviceView& view, float yaw,
                                float pitch, float aspect);

}  // namespace tangible::app
