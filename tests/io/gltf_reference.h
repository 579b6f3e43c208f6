// Runs the independent reference reader ../shared/tools/gltfref.py (Python 3 + numpy) and returns its JSON.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tangible::test {

// Debian's python3 has numpy (python3-numpy); a python3 earlier on PATH (pyenv) may not.
inline std::string reference_python() {
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

// gltfref.py <args...>; fails the test if it does not exit 0 with JSON on stdout.
inline nlohmann::json run_gltfref(const std::vector<std::string>& args) {
  std::string cmd = reference_python() + " '" + (shared_tools_dir() / "gltfref.py").string() + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " 2>&1";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  INFO("command: " << cmd << "\noutput: " << out.substr(0, 2000));
  REQUIRE(status == 0);
  nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  REQUIRE_FALSE(j.is_discarded());
  return j;
}

// A JSON array [x, y, z] of gltfref's output as a vector.
inline Eigen::Vector3d json_vec3(const nlohmann::json& j) {
  return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

}  // namespace tangible::test
