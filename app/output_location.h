// output_location: where the window and the main job put what they make (projects, plans, booklets, take
// journals, exported takes). Never into the program's own folders (the bundled assets, the build or install
// folder): the folder of the user's own file when it is writable, else a per-user folder,
// $XDG_DATA_HOME/tangible/<stem> (default ~/.local/share/tangible/<stem>).
#pragma once

#include <string>

namespace tangible::app {

// $XDG_DATA_HOME/tangible, or $HOME/.local/share/tangible, or /tmp/tangible-<uid> without a home (not
// created).
std::string user_output_root();

// True when `path` is inside the program's own folders: under assets_dir(), or in the executable's folder.
bool inside_program_folders(const std::string& path);

// Folder for the outputs about `source_path` (a character or project file): its parent folder when that is
// the user's (not inside_program_folders) and writable, else user_output_root()/<stem of source_path>.
// Not created: callers create it when they write.
std::string output_folder_for(const std::string& source_path);

}  // namespace tangible::app
