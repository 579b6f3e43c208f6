// FileBrowser: a small built-in "open file" dialog drawn with ImGui (no native dialog dependency):
// folders first, then files with one of the accepted endings; a path field accepts typed paths. A running
// script reads what it lists (open_dialog.folder, open_dialog.files: one name a line).
#pragma once

#include <string>
#include <vector>

namespace tangible::app {

class FileBrowser {
 public:
  // `endings`: lower-case, with the dot (".glb", ".gltf", ".tangible.json"); a file is listed when its
  // lower-cased name ends with one.
  explicit FileBrowser(std::vector<std::string> endings);
  void open(const std::string& start_folder);  // shows the dialog from the next draw()
  bool is_open() const { return open_request_ || shown_; }
  const std::string& folder() const { return folder_; }  // the folder listed (absolute)
  // Draws the dialog if open; returns true once when the user picked a file (then `picked()` holds it).
  bool draw(const char* title);
  const std::string& picked() const { return picked_; }

 private:
  void list(const std::string& folder);
  std::vector<std::string> extensions_;
  std::string folder_, picked_, error_;
  char path_field_[1024] = {};
  std::vector<std::string> dirs_, files_;
  bool open_request_ = false;
  bool shown_ = false;  // drawn last frame
  int selected_ = -1;
};

}  // namespace tangible::app
