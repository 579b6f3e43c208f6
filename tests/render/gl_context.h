// The render tests' one offscreen GL context (EGL surfaceless), made on first use.
#pragma once

#include <catch2/catch.hpp>

#include "render/offscreen_context.h"

namespace tangible::test {

// Fails the calling test when no context can be made (no EGL device). Made current again on every call: a
// test that made (and destroyed) a context of its own leaves none current, and a whole-binary run (not one
// test per process, as ctest does) then found GL limits of 0 in the next test.
inline render::OffscreenContext& gl_context() {
  static auto ctx = render::OffscreenContext::create();
  if (!ctx) FAIL(ctx.error());
  if (Status s = (*ctx)->make_current(); !s) FAIL(s.error());
  return **ctx;
}

}  // namespace tangible::test
