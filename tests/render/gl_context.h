// The render tests' one offscreen GL context (EGL surfaceless), made on first use.
#pragma once

#include <catch2/catch.hpp>

#include "render/offscreen_context.h"

namespace tangible::test {

// Fails the calling test when no context can be made (no EGL device).
inline render::OffscreenContext& gl_context() {
  static auto ctx = render::OffscreenContext::create();
  if (!ctx) FAIL(ctx.error());
  return **ctx;
}

}  // namespace tangible::test
