// RenderTarget: an off-screen framebuffer (colour RGBA8 + depth), optionally multisampled, that can be
// read back to memory. Used by headless rendering and tests; the app draws into the window instead.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/result.h"
#include "render/gl.h"

namespace tangible::render {

// Pixels read back from a framebuffer: #width x #height RGBA8, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // 4 * width * height bytes
};

class RenderTarget {
 public:
  // `samples` > 1 renders multisampled and resolves on read_pixels (costly on llvmpipe: exports only).
  static Result<RenderTarget> create(int width, int height, int samples = 1);
  RenderTarget() = default;
  ~RenderTarget();
  RenderTarget(RenderTarget&& other) noexcept;
  RenderTarget& operator=(RenderTarget&& other) noexcept;

  void bind() const;  // binds the framebuffer and sets the viewport
  int width() const { return width_; }
  int height() const { return height_; }
  Image read_pixels() const;

 private:
  void release();
  int width_ = 0, height_ = 0, samples_ = 1;
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  GLuint resolve_fbo_ = 0, resolve_color_ = 0;  // multisampled targets only
};

// Reads the currently bound read framebuffer (e.g. a window's back buffer), rows top to bottom.
Image read_framebuffer(int width, int height);

}  // namespace tangible::render
