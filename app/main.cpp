// tangible: entry point. With a subcommand, runs it; without one, opens the window on a character (the
// demo dragon by default), or runs the headless main job when there is no display.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "app/assets_dir.h"
#include "app/command.h"
#include "app/gui/tabs.h"
#include "app/main_job.h"
#include "app/version.h"

namespace tangible::app {

std::vector<CommandSpec>& command_registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}

}  // namespace tangible::app

int main(int argc, char** argv) {
  using namespace tangible::app;
  CLI::App cli{
      "Tangible: animate a rigged glTF character with a small modular physical controller.\n"
      "Without a command, opens the window on FILE (default: the last project or character opened, "
      "else the bundled demo dragon)."};
  cli.set_version_flag("--version", std::string("tangible ") + kTangibleVersion);
  MainJobOptions main_opts;
  cli.add_option("file", main_opts.file, "Character (.glb/.gltf) or project (.tangible.json) to open");
  cli.add_option("--screenshot", main_opts.screenshot,
                 "Save the window as PNG after --frames frames, then exit");
  cli.add_option("--frames", main_opts.frames, "Frames to run before --screenshot (default 30)");
  cli.add_option("--bench-frames", main_opts.bench_frames, "Render N frames and print the median frame time");
  cli.add_flag("--auto-reduce", main_opts.auto_reduce,
               "Window: run the reduction once open (with --screenshot: wait)");
  cli.add_option("--script", main_opts.script,
                 "Window: run the actions of this file (click, drag, key, wait, screenshot, probe, expect), "
                 "then exit (non-zero when one fails; syntax in app/gui/README.md)");
  cli.add_option("--tab", main_opts.tab, "Window: tab to show once ready")
      ->check(CLI::IsMember(tab_option_words()));
  cli.add_option("--ui-scale", main_opts.ui_scale,
                 "Window: size of text and widgets (1 = 96 dpi; default: the monitor's content scale)")
      ->check(CLI::Range(0.5f, 4.0f));
  cli.add_flag("--headless", main_opts.headless, "Run the headless main job even when a display exists");
  cli.add_option("--out", main_opts.out_dir,
                 "Output folder of the headless main job (default: beside FILE, or "
                 "$XDG_DATA_HOME/tangible/<name> for the bundled characters)");

  std::map<const CLI::App*, Runner> runners;
  for (const CommandSpec& spec : command_registry()) {
    CLI::App* sub = cli.add_subcommand(spec.name, spec.help);
    runners[sub] = spec.setup(*sub);
  }
  cli.require_subcommand(0, 1);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }
  for (const CLI::App* sub : cli.get_subcommands())
    if (auto it = runners.find(sub); it != runners.end()) return it->second();
  return run_main_job(main_opts);
}
