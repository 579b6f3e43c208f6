// RecentFiles: the characters and projects opened lately, newest first, kept in
// $XDG_CONFIG_HOME/tangible/recent.txt (or ~/.config/...), one absolute path a line.
#pragma once

#include <string>
#include <vector>

namespace tangible::app {

class RecentFiles {
 public:
  explicit RecentFiles(std::string store_path = default_store_path());
  static std::string default_store_path();
  const std::vector<std::string>& paths() const { return paths_; }
  void add(const std::string& path);  // moves it to the front, keeps at most 10; saves
  void clear();

 private:
  void save() const;
  std::string store_;
  std::vector<std::string> paths_;
};

}  // namespace tangible::app
