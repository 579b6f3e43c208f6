// Paths of the bundled data: assets/ in the source tree, or beside the installed executable, or
// $TANGIBLE_ASSETS when set. For the code that only wants these (the window, the main job); the command
// registry is in app/command.h.
#pragma once

#include <string>

namespace tangible::app {

std::string assets_dir();
std::string demo_character_path();  // the demo dragon, assets_dir() + "/dragon.glb"

}  // namespace tangible::app
