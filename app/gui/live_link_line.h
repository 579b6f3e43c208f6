// The Live tab's link line: the decoder's figures for the bound device (messages received, samples
// recovered and lost, the longest gap between two samples of one part), coloured by how good they are, with
// a tooltip; a running script reads them as live.link_received / link_lost / samples_lost / device_gaps.
#pragma once

#include "app/gui/live_panel.h"

namespace tangible::app {

// Draws nothing until the device is bound. Call inside the Live tab's ImGui window.
void draw_link_quality(const LivePanelState& s);

}  // namespace tangible::app
