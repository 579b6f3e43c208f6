// The program's version, shown by `tangible --version` and Help > About. Equal to project(VERSION) in the
// top-level CMakeLists.txt (tests/app/window_state.cpp checks it).
#pragma once

namespace tangible::app {

inline constexpr const char* kTangibleVersion = "0.1.0";

}  // namespace tangible::app
