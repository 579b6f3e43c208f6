#include "render/render_target.h"

#include <cstring>
#include <string>
#include <utility>

namespace tangible::render {

Result<RenderTarget> RenderTarget::create(int width, int height, int samples) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    return Error{"render target: size " + std::to_string(width) + "x" + std::to_string(height) +
                 " is out of range (1..16384)"};
  RenderTarget t;
  t.width_ = width;
  t.height_ = height;
  t.samples_ = samples > 1 ? samples : 1;
  glGenFramebuffers(1, &t.fbo_);
  glGenRenderbuffers(1, &t.color_);
  glGenRenderbuffers(1, &t.depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, t.color_);
  if (t.samples_ > 1)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, t.samples_, GL_RGBA8, width, height);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, t.depth_);
  if (t.samples_ > 1)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, t.samples_, GL_DEPTH_COMPONENT24, width, height);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return Error{"render target: framebuffer incomplete (" + std::to_string(width) + "x" +
                 std::to_string(height) + ", " + std::to_string(t.samples_) + " samples)"};
  if (t.samples_ > 1) {
    glGenFramebuffers(1, &t.resolve_fbo_);
    glGenRenderbuffers(1, &t.resolve_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, t.resolve_color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, t.resolve_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.resolve_color_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"render target: resolve framebuffer incomplete"};
  }
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo_);
  return t;
}

RenderTarget::~RenderTarget() { release(); }

void RenderTarget::release() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
  GLuint rbs[] = {color_, depth_, resolve_color_};
  for (GLuint rb : rbs)
    if (rb) glDeleteRenderbuffers(1, &rb);
  fbo_ = color_ = depth_ = resolve_fbo_ = resolve_color_ = 0;
}

RenderTarget::RenderTarget(RenderTarget&& o) noexcept { *this = std::move(o); }

RenderTarget& RenderTarget::operator=(RenderTarget&& o) noexcept {
  if (this != &o) {
    release();
    width_ = o.width_;
    height_ = o.height_;
    samples_ = o.samples_;
    fbo_ = std::exchange(o.fbo_, 0);
    color_ = std::exchange(o.color_, 0);
    depth_ = std::exchange(o.depth_, 0);
    resolve_fbo_ = std::exchange(o.resolve_fbo_, 0);
    resolve_color_ = std::exchange(o.resolve_color_, 0);
  }
  return *this;
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

Image RenderTarget::read_pixels() const {
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  }
  Image image = read_framebuffer(width_, height_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  return image;
}

Image read_framebuffer(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  // GL's rows go bottom to top; images go top to bottom.
  const size_t row = static_cast<size_t>(width) * 4;
  std::vector<uint8_t> tmp(row);
  for (int y = 0; y < height / 2; ++y) {
    uint8_t* a = image.rgba.data() + row * y;
    uint8_t* b = image.rgba.data() + row * (height - 1 - y);
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return image;
}

}  // namespace tangible::render
