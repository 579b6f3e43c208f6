// image_io: PNG files (stb_image_write / stb_image; libstb.so holds the implementations).
#pragma once

#include <string>

#include "core/common/result.h"
#include "render/render_target.h"

namespace tangible::render {

// Writes `image` (RGBA8, rows top to bottom) as PNG. Errors name the path.
Status write_png(const std::string& path, const Image& image);

// Reads a PNG (any channel count) as RGBA8. Errors name the path.
Result<Image> read_png(const std::string& path);

// Simple content statistics, for checks that a picture shows something.
struct ImageStats {
  int distinct_colors = 0;        // number of distinct RGB values (capped at 65536)
  double non_background = 0.0;    // fraction of pixels differing from the top-left pixel by > 24 (max channel)
  double luminance_stddev = 0.0;  // 0..255
};
ImageStats image_stats(const Image& image);

}  // namespace tangible::render
