#include "app/main_job.h"

#include <cstdio>
#include <cstdlib>

#include "app/command.h"
#include "app/gui/gui_app.h"

namespace tangible::app {

int run_info_command(const std::string& file, bool json);  // app/commands/info.cpp

int run_main_job(const MainJobOptions& options) {
  const std::string file = options.file.empty() ? demo_character_path() : options.file;
  const char* display = std::getenv("DISPLAY");
  if (!options.headless && display && *display) {
    MainJobOptions window_options = options;
    window_options.file = file;
    return run_gui(window_options);
  } else {
    std::fprintf(stderr, "tangible: no display found; running the headless pipeline on %s\n", file.c_str());
  }
  return run_info_command(file, false);
}

}  // namespace tangible::app
