// ui_font_file: the proportional TrueType font the window and the booklet's pictures draw text with.
// Looked up in order: $TANGIBLE_FONT (a .ttf file; "builtin" = none), DejaVu Sans (Debian/Ubuntu fonts-dejavu-core, which
// ./build.sh installs), Noto Sans, Liberation Sans. "" when none is installed (callers fall back to a
// built-in pixel font and say so).
#pragma once

#include <string>

namespace tangible::app {

std::string ui_font_file();

// The window's base text size in pixels at UI scale 1 (ImGui's built-in font is 13 px; DejaVu Sans reads
// like it at 15 px).
inline constexpr float kUiFontPixels = 15.0f;

}  // namespace tangible::app
