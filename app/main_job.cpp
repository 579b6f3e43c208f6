#include "app/main_job.h"

#include <cstdio>
#include <cstdlib>

#include "app/assets_dir.h"
#include "app/gui/gui_app.h"
#include "app/headless_pipeline.h"

namespace tangible::app {

int run_main_job(const MainJobOptions& options) {
  const char* display = std::getenv("DISPLAY");
  // The window without a file reopens the last project (app/model/session_restore.h); the headless
  // pipeline runs on the demo.
  if (!options.headless && display && *display) return run_gui(options);
  const std::string file = options.file.empty() ? demo_character_path() : options.file;
  std::fprintf(stderr, "tangible: %s; running the headless pipeline on %s\n",
               options.headless ? "--headless given" : "no display found", file.c_str());
  return run_headless_pipeline(file,
                               options.out_dir.empty() ? default_pipeline_out_dir(file) : options.out_dir);
}

}  // namespace tangible::app
