// ui_font: the window's ImGui font, a proportional TrueType font (app/ui_font_file.h) at kUiFontPixels times
// the UI scale, rasterised for sharp glyphs at whole pixels (the atlas is sampled nearest: gui_app.cpp).
// Falls back to ImGui's built-in pixel font when no TrueType font is installed.
#pragma once

#include <string>

struct ImGuiIO;

namespace tangible::app {

// Adds the font to io.Fonts (before the backend builds the atlas). Returns the file used, "" for the
// built-in fallback.
std::string load_ui_font(ImGuiIO& io, float ui_scale);

}  // namespace tangible::app
