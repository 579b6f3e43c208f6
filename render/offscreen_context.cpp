#include "render/offscreen_context.h"

#include <cstring>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

namespace tangible::render {

namespace {

std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    default: return "EGL error " + std::to_string(code);
  }
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

}  // namespace

Result<std::unique_ptr<OffscreenContext>> OffscreenContext::create() {
  const char* client_exts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client_exts, "EGL_MESA_platform_surfaceless"))
    return Error{"offscreen GL: EGL_MESA_platform_surfaceless is missing (install libegl-mesa0 and libgl1-mesa-dri)"};
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) return Error{"offscreen GL: eglGetPlatformDisplayEXT is unavailable"};
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return Error{"offscreen GL: no surfaceless EGL display"};
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor))
    return Error{"offscreen GL: eglInitialize failed: " + egl_error_name(eglGetError())};

  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint config_count = 0;
  // Surfaceless contexts need no config on Mesa, but pick one when offered (some drivers require it).
  if (!eglChooseConfig(display, config_attribs, &config, 1, &config_count) || config_count == 0) config = nullptr;
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(display);
    return Error{"offscreen GL: eglBindAPI(EGL_OPENGL_API) failed: " + egl_error_name(eglGetError())};
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, config ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                        context_attribs);
  if (context == EGL_NO_CONTEXT) {
    const EGLint code = eglGetError();
    eglTerminate(display);
    return Error{"offscreen GL: no OpenGL 3.3 core context: " + egl_error_name(code)};
  }
  std::unique_ptr<OffscreenContext> out(new OffscreenContext());
  out->display_ = display;
  out->context_ = context;
  if (Status s = out->make_current(); !s) return Error{s.error()};
  return out;
}

OffscreenContext::~OffscreenContext() {
  if (!display_) return;
  auto display = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display, static_cast<EGLContext>(context_));
  // No eglTerminate: the surfaceless display is shared by every context of the process.
}

Status OffscreenContext::make_current() {
  if (!eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                      static_cast<EGLContext>(context_)))
    return Error{"offscreen GL: eglMakeCurrent failed: " + egl_error_name(eglGetError())};
  return {};
}

std::string OffscreenContext::description() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + " / " + (version ? version : "?");
}

}  // namespace tangible::render
