// FileBrowser: a small built-in "open file" dialog drawn with ImGui (no native dialog dependency):
// folders first, then files with one of the accepted extensions; a path field accepts typed paths.
#pragma once

#include <string>
#include <vector>

namespace tangible::app {

class FileBrowser {
 public:
  // `extensions`: lower-case, with the dot (".glb", ".gltf", ".json").
  explicit FileBrowser(std::vector<std::string> extensions);
  void open(const std::string& start_folder);  // shows the dialog from the next draw()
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
  int selected_ = -1;
};

}  // namespace tangible::app
