// The Live tab's calibration: Calibrate (the device held straight: its readings become the zero), a
// confirmation when the device reads far from straight, what is stored, and Reset calibration. With the
// built-in simulator Calibrate is unavailable and says why: the simulator's angles are exact, and it moves
// through the sample poses, so a zero taken from it would bend every pose after it. The calibration lives in
// the Workspace and is saved with the project (Workspace::save_project).
#pragma once

#include "app/gui/live_panel.h"
#include "hw/device_state.h"

namespace tangible::app {

// Draws the calibration controls for the connected device `state` (its attached joint parts' angles).
void draw_calibration(LivePanelState& s, Workspace& ws, const hw::DeviceState& state);

// Why Calibrate cannot be pressed now ("" = it can): the built-in simulator, or no joint part with angles.
std::string calibrate_blocked_reason(const LivePanelState& s, const hw::DeviceState& state);

}  // namespace tangible::app
