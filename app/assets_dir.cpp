#include "app/assets_dir.h"

#include <cstdlib>
#include <filesystem>

namespace tangible::app {

std::string assets_dir() {
  if (const char* env = std::getenv("TANGIBLE_ASSETS")) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // Installed (cmake --install, the .deb): PREFIX/bin/tangible finds PREFIX/share/tangible, wherever the
    // prefix was moved to.
    const auto installed = (exe.parent_path() / ".." / "share" / "tangible").lexically_normal();
    if (std::filesystem::exists(installed / "dragon.glb", ec)) return installed.string();
    const auto beside = exe.parent_path() / "assets";
    if (std::filesystem::exists(beside / "dragon.glb", ec)) return beside.string();
  }
  return TANGIBLE_ASSETS_DIR;
}

std::string demo_character_path() { return assets_dir() + "/dragon.glb"; }

}  // namespace tangible::app
