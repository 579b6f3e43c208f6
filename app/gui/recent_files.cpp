#include "app/gui/recent_files.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace tangible::app {

std::string RecentFiles::default_store_path() {
  namespace fs = std::filesystem;
  fs::path dir;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) dir = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home) dir = fs::path(home) / ".config";
  else return "";
  return (dir / "tangible" / "recent.txt").string();
}

RecentFiles::RecentFiles(std::string store_path) : store_(std::move(store_path)) {
  if (store_.empty()) return;
  std::ifstream in(store_);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && paths_.size() < 10) paths_.push_back(line);
  std::ifstream folder(last_folder_store());
  std::getline(folder, last_folder_);
}

std::string RecentFiles::last_folder_store() const {
  return store_.empty() ? std::string()
                        : (std::filesystem::path(store_).parent_path() / "last-folder.txt").string();
}

void RecentFiles::set_last_folder(const std::string& folder) {
  if (folder == last_folder_) return;
  last_folder_ = folder;
  if (store_.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(store_).parent_path(), ec);
  std::ofstream(last_folder_store()) << last_folder_ << '\n';
}

void RecentFiles::add(const std::string& path) {
  std::error_code ec;
  std::string absolute = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) absolute = path;
  std::erase(paths_, absolute);
  paths_.insert(paths_.begin(), absolute);
  if (paths_.size() > 10) paths_.resize(10);
  save();
}

void RecentFiles::clear() {
  paths_.clear();
  save();
}

void RecentFiles::save() const {
  if (store_.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(store_).parent_path(), ec);
  std::ofstream out(store_);
  for (const auto& p : paths_) out << p << '\n';
}

}  // namespace tangible::app
