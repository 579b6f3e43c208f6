// Runs the Khronos glTF-Validator on a written file (tests only). Returns {errors, summary}; errors = -1
// when the validator could not run (node or the module missing).
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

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

// The check most export tests end with: the file passes the validator with 0 errors. A missing validator
// fails the test (./build.sh test installs it), so that an export is never called valid unchecked.
inline void check_gltf_validator_clean(const std::filesystem::path& file) {
  if (!have_gltf_validator())
    FAIL("tests/validator/node_modules/gltf-validator is absent (./build.sh test installs it)");
  const ValidatorResult v = validate_gltf_file(file);
  INFO(v.output);
  CHECK(v.errors == 0);
}

}  // namespace tangible::test
