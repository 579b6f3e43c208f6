// The `tangible` subcommands. Each lives in app/commands/<name>.cpp and registers itself with a static
// RegisterCommand, so adding a command touches no other file.
//
//   static tangible::app::RegisterCommand register_info{{"info", "Summarise a rigged glTF character",
//       [](CLI::App& cmd) -> tangible::app::Runner {
//         auto opts = std::make_shared<Options>();
//         cmd.add_option("file", opts->file, "...")->required();
//         return [opts] { return run_info(*opts); };   // returns the process exit status
//       }}};
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "app/assets_dir.h"  // most commands default to the bundled data

namespace tangible::app {

using Runner = std::function<int()>;

struct CommandSpec {
  std::string name;
  std::string help;
  std::function<Runner(CLI::App&)> setup;  // adds options to the subcommand, returns what runs it
};

std::vector<CommandSpec>& command_registry();

struct RegisterCommand {
  explicit RegisterCommand(CommandSpec spec) { command_registry().push_back(std::move(spec)); }
};

}  // namespace tangible::app
