// The Live tab's small widgets: tooltips and screen points a running script can read (live.tooltip,
// @live.NAME), and coloured or greyed text that wraps at the panel's edge. Used by live_panel.cpp and
// live_takes.cpp; call them inside an ImGui frame.
#pragma once

#include <imgui.h>

#include <string>

namespace tangible::app {

// A tooltip for the item just drawn, when hovered; a running script reads it as live.tooltip.
void item_tooltip(const char* text);
// The item just drawn as a screen point a script can `move` to (`@live.NAME`), e.g. a text with a tooltip.
void publish_item_point(const char* name);
// Coloured or greyed text that wraps at the panel's edge (TextColored/TextDisabled do not wrap).
void text_wrapped_coloured(const ImVec4& colour, const std::string& text);
void text_wrapped_disabled(const std::string& text);
// After the last item: the text on the same line when it fits there, else wrapped on the next.
void text_disabled_beside(const std::string& text);

}  // namespace tangible::app
