// RecentFiles: the characters and projects opened lately, newest first, kept in
// $XDG_CONFIG_HOME/tangible/recent.txt (or ~/.config/...), one absolute path a line; and the folder the Open
// dialog was last in, beside it in last-folder.txt (one line), where the dialog starts next time.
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
  const std::string& last_folder() const { return last_folder_; }  // "" when none
  void set_last_folder(const std::string& folder);                 // saves when it changed

 private:
  void save() const;
  std::string last_folder_store() const;  // last-folder.txt beside the store ("" without a store)
  std::string store_;
  std::vector<std::string> paths_;
  std::string last_folder_;
};

}  // namespace tangible::app
