#include "render/image_io.h"

#include <cmath>
#include <cstdlib>
#include <unordered_set>

#include <stb_image.h>
#include <stb_image_write.h>

namespace tangible::render {

Status write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    return Error{path + ": cannot write an empty or inconsistent image"};
  if (!stbi_write_png(path.c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4))
    return Error{path + ": cannot write PNG (folder missing or not writable?)"};
  return {};
}

Result<Image> read_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!data) return Error{path + ": cannot read image: " + (stbi_failure_reason() ? stbi_failure_reason() : "?")};
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.assign(data, data + static_cast<size_t>(w) * h * 4);
  stbi_image_free(data);
  return image;
}

ImageStats image_stats(const Image& image) {
  ImageStats stats;
  const size_t n = static_cast<size_t>(image.width) * image.height;
  if (n == 0) return stats;
  std::unordered_set<uint32_t> colors;
  const uint8_t* bg = image.rgba.data();
  size_t differing = 0;
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = image.rgba.data() + 4 * i;
    if (colors.size() < 65536) colors.insert(uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | p[2]);
    int diff = 0;
    for (int c = 0; c < 3; ++c) diff = std::max(diff, std::abs(int(p[c]) - int(bg[c])));
    if (diff > 24) ++differing;
    const double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    sum += y;
    sum2 += y * y;
  }
  stats.distinct_colors = static_cast<int>(colors.size());
  stats.non_background = static_cast<double>(differing) / n;
  const double mean = sum / n;
  stats.luminance_stddev = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  return stats;
}

}  // namespace tangible::render
