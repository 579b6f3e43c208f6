#include "app/output_location.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "app/assets_dir.h"

namespace tangible::app {

namespace fs = std::filesystem;

namespace {

// `path` made absolute and normal, following symbolic links of the parts that exist.
fs::path canonical_guess(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

bool is_within(const fs::path& path, const fs::path& folder) {
  if (folder.empty()) return false;
  const fs::path rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::string user_output_root() {
  if (const char* data = std::getenv("XDG_DATA_HOME"); data && *data == '/')
    return (fs::path(data) / "tangible").string();
  if (const char* home = std::getenv("HOME"); home && *home)
    return (fs::path(home) / ".local" / "share" / "tangible").string();
  return "/tmp/tangible-" + std::to_string(getuid());
}

bool inside_program_folders(const std::string& path) {
  const fs::path p = canonical_guess(path);
  if (is_within(p, canonical_guess(assets_dir()))) return true;
  // The executable's own folder (not its subfolders: a build tree holds the tests' scratch folders).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return !ec && p.parent_path() == canonical_guess(exe.parent_path());
}

std::string output_folder_for(const std::string& source_path) {
  const fs::path source = canonical_guess(source_path);
  const fs::path folder = source.parent_path();
  if (!inside_program_folders(source.string()) && access(folder.c_str(), W_OK) == 0) return folder.string();
  std::string stem = source.stem().string();
  if (const auto dot = stem.find(".tangible"); dot != std::string::npos) stem.resize(dot);  // project files
  return (fs::path(user_output_root()) / (stem.empty() ? "untitled" : stem)).string();
}

}  // namespace tangible::app
