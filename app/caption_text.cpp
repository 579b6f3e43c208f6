#include "app/caption_text.h"

#include <stb_truetype.h>  // implementation in Debian's libstb

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

namespace tangible::app {

namespace {

// UTF-8 to code points; a malformed byte becomes U+FFFD.
std::vector<int> decode_utf8(const std::string& s) {
  std::vector<int> out;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + len > s.size()) {
      out.push_back(0xFFFD), ++i;
      continue;
    }
    int cp = len == 1 ? c : c & (0x7F >> len);
    for (int k = 1; k < len; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += len;
  }
  return out;
}

struct CaptionFont {
  stbtt_fontinfo info{};
  std::vector<unsigned char> data;
};

float advance_of(const CaptionFont& f, float scale, const std::vector<int>& text, size_t from, size_t to) {
  float x = 0;
  for (size_t i = from; i < to; ++i) {
    int adv = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(&f.info, text[i], &adv, &lsb);
    x += adv * scale;
    if (i + 1 < to) x += scale * stbtt_GetCodepointKernAdvance(&f.info, text[i], text[i + 1]);
  }
  return x;
}

// Breaks `text` at spaces (and its own newlines) into lines no wider than `width` pixels.
std::vector<std::vector<int>> wrap(const CaptionFont& f, float scale, const std::vector<int>& text,
                                   float width) {
  std::vector<std::vector<int>> lines(1);
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '\n') {
      lines.emplace_back();
      ++i;
      continue;
    }
    size_t end = i;
    while (end < text.size() && text[end] != ' ' && text[end] != '\n') ++end;
    std::vector<int> candidate = lines.back();
    if (!candidate.empty()) candidate.push_back(' ');
    candidate.insert(candidate.end(), text.begin() + i, text.begin() + end);
    if (!lines.back().empty() && advance_of(f, scale, candidate, 0, candidate.size()) > width)
      lines.push_back(std::vector<int>(text.begin() + i, text.begin() + end));
    else
      lines.back() = std::move(candidate);
    i = end < text.size() && text[end] == ' ' ? end + 1 : end;
  }
  return lines;
}

// Blends one line of glyphs in `rgb` onto the image, baseline at `baseline` pixels from the top.
void draw_line(render::Image& image, const CaptionFont& f, float scale, const std::vector<int>& line,
               float x0, float baseline, const unsigned char rgb[3]) {
  float x = x0;
  for (size_t i = 0; i < line.size(); ++i) {
    int adv = 0, lsb = 0;
    stbtt_GetCodepointHMetrics(&f.info, line[i], &adv, &lsb);
    int gx0, gy0, gx1, gy1;
    stbtt_GetCodepointBitmapBox(&f.info, line[i], scale, scale, &gx0, &gy0, &gx1, &gy1);
    const int w = gx1 - gx0, h = gy1 - gy0;
    if (w > 0 && h > 0) {
      std::vector<unsigned char> glyph(static_cast<size_t>(w) * h);
      stbtt_MakeCodepointBitmap(&f.info, glyph.data(), w, h, w, scale, scale, line[i]);
      const int ox = static_cast<int>(std::lround(x)) + gx0,
                oy = static_cast<int>(std::lround(baseline)) + gy0;
      for (int y = 0; y < h; ++y)
        for (int gx = 0; gx < w; ++gx) {
          const int px = ox + gx, py = oy + y;
          if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
          const float a = glyph[static_cast<size_t>(y) * w + gx] / 255.0f;
          unsigned char* p = &image.rgba[4 * (static_cast<size_t>(py) * image.width + px)];
          for (int c = 0; c < 3; ++c)
            p[c] = static_cast<unsigned char>(std::lround(p[c] + (rgb[c] - p[c]) * a));
        }
    }
    x += adv * scale;
    if (i + 1 < line.size()) x += scale * stbtt_GetCodepointKernAdvance(&f.info, line[i], line[i + 1]);
  }
}

}  // namespace

Status draw_caption(render::Image& image, const std::string& font_file, const std::string& title,
                    const std::string& subtitle) {
  CaptionFont font;
  std::ifstream in(font_file, std::ios::binary);
  if (!in) return Error{font_file + ": cannot open the font"};
  font.data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (font.data.empty() ||
      !stbtt_InitFont(&font.info, font.data.data(), stbtt_GetFontOffsetForIndex(font.data.data(), 0)))
    return Error{font_file + ": not a TrueType font"};
  const float unit = static_cast<float>(image.height) / 768.0f;
  const float margin = 18.0f * unit, width = static_cast<float>(image.width) - 2 * margin;
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&font.info, &ascent, &descent, &gap);
  float y = margin;
  const auto block = [&](const std::string& text, float pixels, const unsigned char rgb[3]) {
    if (text.empty()) return;
    const float scale = stbtt_ScaleForPixelHeight(&font.info, pixels);
    for (const auto& line : wrap(font, scale, decode_utf8(text), width)) {
      draw_line(image, font, scale, line, margin, y + ascent * scale, rgb);
      y += (ascent - descent + gap) * scale;
    }
    y += 0.3f * pixels;
  };
  static const unsigned char kTitleInk[3] = {31, 33, 41}, kTextInk[3] = {64, 69, 77};
  block(title, 36.0f * unit, kTitleInk);
  block(subtitle, 22.0f * unit, kTextInk);
  return {};
}

}  // namespace tangible::app
