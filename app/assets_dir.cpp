#include "app/assets_dir.h"

#include <cstdlib>
#include <filesystem>

namespace tangible::app {

std::string assets_dir() {
  if (const char* env = std::getenv("TANGIBLE_ASSETS")) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = exe.parent_path() / "assets";
    if (std::filesystem::exists(beside / "dragon.glb")) return beside.string();
  }
  return TANGIBLE_ASSETS_DIR;
}

std::string demo_character_path() { return assets_dir() + "/dragon.glb"; }

}  // namespace tangible::app
