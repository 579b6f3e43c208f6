// Runs the Khronos glTF-Validator on a written file (tests only). Returns {errors, summary}; errors = -1
// when the validator could not run (node or the module missing): callers WARN and skip then.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace tangible::test {

struct ValidatorResult {
  int errors = -1;
  std::string output;
};

inline bool have_gltf_validator() {
  return std::filesystem::exists(source_dir() / "tests/validator/node_modules/gltf-validator");
}

inline ValidatorResult validate_gltf_file(const std::filesystem::path& file) {
  ValidatorResult r;
  const std::string cmd =
      "node " + (source_dir() / "tests/io/validate_gltf_file.js").string() + " '" + file.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  pclose(p);
  const auto at = r.output.find("\"numErrors\":");
  if (at != std::string::npos) r.errors = std::stoi(r.output.substr(at + 12));
  return r;
}

}  // namespace tangible::test
