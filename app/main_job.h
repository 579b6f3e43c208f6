// The main job: what `tangible` does without a subcommand.
#pragma once

#include <string>

namespace tangible::app {

struct MainJobOptions {
  std::string file;        // character or project; empty: the window reopens the last one, else the demo
  std::string screenshot;  // PNG path: save the window after `frames` frames and exit
  int frames = 30;
  int bench_frames = 0;    // > 0: render this many frames, print the median frame time, exit
  std::string tab;         // window: tab to show once ready (inspect, kit, reduce, instructions, live)
  bool headless = false;   // force the headless pipeline
  bool auto_reduce = false; // window: press Reduce once it opens (tests, docs screenshots)
  std::string script;      // window: file of scripted actions (app/gui/ui_script.h); exit status = its outcome
  float ui_scale = 0.0f;   // window: > 0 replaces the monitor's content scale (tests: 2 under xvfb)
  std::string out_dir;     // headless outputs; "" = default_pipeline_out_dir(file)
};

// Opens the window when a display exists (and `headless` is false), else runs the headless pipeline.
int run_main_job(const MainJobOptions& options);

}  // namespace tangible::app
