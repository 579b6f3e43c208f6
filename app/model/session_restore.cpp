#include "app/model/session_restore.h"

#include <filesystem>
#include <system_error>

namespace tangible::app {

std::string startup_file(const std::string& requested, const std::vector<std::string>& recent,
                         const std::string& demo) {
  if (!requested.empty()) return requested;
  for (const std::string& path : recent) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) return path;
  }
  return demo;
}

}  // namespace tangible::app
