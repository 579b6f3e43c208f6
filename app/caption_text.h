// caption_text: the title and subtitle of a booklet picture, drawn onto the rendered image with the
// window's TrueType font (app/ui_font_file.h), top left, in dark ink, wrapped to the picture's width.
#pragma once

#include <string>

#include "core/common/result.h"
#include "render/render_target.h"

namespace tangible::app {

// `font_file`: a .ttf file. Sizes follow the picture's height (a 768-pixel picture: 36-pixel title,
// 22-pixel lines). UTF-8 text (the degree sign stays a degree sign). Errors name the font file.
Status draw_caption(render::Image& image, const std::string& font_file, const std::string& title,
                    const std::string& subtitle);

}  // namespace tangible::app
