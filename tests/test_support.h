// Helpers shared by the tests: where the corpus and scratch space are.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

namespace tangible::test {

inline std::filesystem::path corpus_dir() { return TANGIBLE_CORPUS_DIR; }
inline bool have_corpus() { return std::filesystem::exists(corpus_dir() / "README.md"); }
inline std::filesystem::path source_dir() { return TANGIBLE_SOURCE_DIR; }
inline std::filesystem::path shared_tools_dir() { return TANGIBLE_SHARED_TOOLS_DIR; }

// A fresh scratch folder for one test, under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const char* env = std::getenv("TANGIBLE_TEST_TMP");
  std::filesystem::path dir = env ? env : std::filesystem::temp_directory_path() / "tangible-tests";
  dir /= name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace tangible::test

// Tests that read ../shared/corpus are tagged [corpus] (left out of ctest when it is absent) and begin
// with this, so that running the executable by hand also says why it did nothing.
#define TANGIBLE_REQUIRE_CORPUS()                                                         \
  do {                                                                                    \
    if (!::tangible::test::have_corpus()) {                                               \
      WARN("SKIPPED: corpus " << ::tangible::test::corpus_dir() << " is absent");         \
      return;                                                                             \
    }                                                                                     \
  } while (0)
