// run_headless_pipeline: the main job without a display, on one character: reduce with the default kit ->
// assembly instructions booklet (offscreen GL) -> a simulated live session recorded and exported as an
// animated glTF. Prints where each output is; returns the process exit status.
#pragma once

#include <string>

namespace tangible::app {

int run_headless_pipeline(const std::string& rig, const std::string& out_dir);

}  // namespace tangible::app
