// Helpers for the tests that run the `tangible` executable as a child process.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace tangible::test {

inline std::filesystem::path tangible_exe() {
  return std::filesystem::path(TANGIBLE_BINARY_DIR) / "app/tangible";
}

struct Run {
  int status = -1;
  std::string output;  // stdout and stderr
};

// Runs `tangible ARGS` (ARGS already shell-quoted) and collects its output.
inline Run run_tangible(const std::string& args) {
  Run r;
  const std::string cmd = "'" + tangible_exe().string() + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  r.status = pclose(p);
  return r;
}

inline std::string quote(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace tangible::test
