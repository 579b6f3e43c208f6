// OffscreenContext: an OpenGL 3.3+ core context with no window and no X server (EGL, Mesa's surfaceless
// platform). For tests, `tangible render` and other headless exports; the app uses GLFW's context instead.
// Draw into an OffscreenTarget (render_target.h): a surfaceless context has no default framebuffer.
#pragma once

#include <memory>
#include <string>

#include "core/common/result.h"

namespace tangible::render {

class OffscreenContext {
 public:
  // Creates the context and makes it current on the calling thread.
  static Result<std::unique_ptr<OffscreenContext>> create();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  Status make_current();
  // GL_RENDERER and GL_VERSION, for logs ("llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa").
  std::string description() const;

 private:
  OffscreenContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

}  // namespace tangible::render
