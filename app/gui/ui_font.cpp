#include "app/gui/ui_font.h"

#include <imgui.h>

#include <cmath>

#include "app/ui_font_file.h"

namespace tangible::app {

std::string load_ui_font(ImGuiIO& io, float ui_scale) {
  const std::string file = ui_font_file();
  if (!file.empty()) {
    ImFontConfig config;
    // One sample per pixel and advances snapped to whole pixels: every glyph quad lands on the pixel grid,
    // so nearest sampling of the atlas shows the rasteriser's anti-aliased glyphs unchanged.
    config.OversampleH = 1;
    config.OversampleV = 1;
    config.PixelSnapH = true;
    const float pixels = std::round(kUiFontPixels * ui_scale);
    // Latin-1 covers the middle dot of part names and the degree sign.
    if (io.Fonts->AddFontFromFileTTF(file.c_str(), pixels, &config, io.Fonts->GetGlyphRangesDefault()))
      return file;
  }
  ImFontConfig config;
  config.SizePixels = 13.0f * ui_scale;
  io.Fonts->AddFontDefault(&config);
  return "";
}

}  // namespace tangible::app
