// run_gui: the desktop application window (GLFW + Dear ImGui + the render/ scene). Honours the
// MainJobOptions that concern the window: file, --screenshot/--frames, --bench-frames, --auto-reduce.
#pragma once

#include "app/main_job.h"

namespace tangible::app {

// Returns the process exit status. Needs a display (X11); returns 1 with a message when none opens.
int run_gui(const MainJobOptions& options);

}  // namespace tangible::app
