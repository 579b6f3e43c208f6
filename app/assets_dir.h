// Paths of the bundled data (demo characters, kits, plans), the first that applies: $TANGIBLE_ASSETS when
// set; ../share/tangible from the executable (an installed copy: cmake --install, the .deb; it may be moved);
// assets/ beside the executable; assets/ of the source tree it was built from. For the code that only wants
// these (the window, the main job); the command registry is in app/command.h.
#pragma once

#include <string>

namespace tangible::app {

std::string assets_dir();
std::string demo_character_path();  // the demo dragon, assets_dir() + "/dragon.glb"

}  // namespace tangible::app
