#include "app/ui_font_file.h"

#include <cstdlib>
#include <filesystem>

namespace tangible::app {

std::string ui_font_file() {
  if (const char* env = std::getenv("TANGIBLE_FONT"); env && *env) {
    if (std::string(env) == "builtin") return "";  // ImGui's pixel font (for comparisons)
    std::error_code ec;
    if (std::filesystem::is_regular_file(env, ec)) return env;
  }
  static const char* const kCandidates[] = {
      "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
      "/usr/share/fonts/truetype/noto/NotoSans-Regular.ttf",
      "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
  };
  for (const char* path : kCandidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) return path;
  }
  return "";
}

}  // namespace tangible::app
