// run_headless_pipeline: the main job without a display, on one character: reduce with the default kit ->
// assembly instructions booklet (offscreen GL) -> a simulated live session recorded and exported as an
// animated glTF. Prints where each output is; returns the process exit status.
#pragma once

#include <string>

namespace tangible::app {

// `poses`: the --poses SOURCE of app/rig_with_poses.h.
int run_headless_pipeline(const std::string& rig, const std::string& out_dir, const std::string& poses = "");

// Where the outputs go when no folder is given: "<folder of rig>/<stem>-tangible-out" when that folder is
// the user's and writable, else the per-user folder $XDG_DATA_HOME/tangible/<stem> (app/output_location.h),
// never the program's own folders (the bundled demo characters live there).
std::string default_pipeline_out_dir(const std::string& rig);

}  // namespace tangible::app
