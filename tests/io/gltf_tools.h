// The glTF command-line tools the tests run, at the versions pinned in tests/validator/package.json
// (./build.sh test installs them into tests/validator/node_modules): gltf-transform and gltfpack.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace tangible::test {

inline bool have_node() { return std::system("command -v node >/dev/null 2>&1") == 0; }

// Runs a shell command; returns its exit status and its output (stdout and stderr).
inline int run_command(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  return pclose(pipe);
}

// The installed npm package `name` (e.g. "@gltf-transform/cli"); fails the test when it is absent or its
// version is not the one pinned in tests/validator/package.json.
inline std::filesystem::path pinned_tool(const std::string& name) {
  const std::filesystem::path dir = source_dir() / "tests/validator/node_modules" / name;
  if (!std::filesystem::exists(dir / "package.json"))
    FAIL(dir.string() + " is absent (./build.sh test installs it)");
  std::ifstream pin(source_dir() / "tests/validator/package.json");
  std::ifstream installed(dir / "package.json");
  const std::string wanted = nlohmann::json::parse(pin)["dependencies"].value(name, "");
  const std::string have = nlohmann::json::parse(installed).value("version", "");
  INFO(name << ": installed " << have << ", pinned " << wanted);
  REQUIRE(!wanted.empty());
  REQUIRE(have == wanted);
  return dir;
}

// `node <package>/<script> ARGS` (ARGS already shell-quoted); fails the test unless it exits 0 and `out`
// exists afterwards.
inline void run_pinned_tool(const std::string& package, const std::string& script, const std::string& args,
                            const std::filesystem::path& out) {
  const std::string cmd = "node '" + (pinned_tool(package) / script).string() + "' " + args;
  std::string output;
  const int status = run_command(cmd, output);
  INFO("command: " << cmd << "\noutput: " << output);
  REQUIRE(status == 0);
  REQUIRE(std::filesystem::exists(out));
}

inline std::string shell_quote(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// `gltf-transform <command> in out [options]`.
inline void gltf_transform(const std::string& command, const std::filesystem::path& in,
                           const std::filesystem::path& out, const std::string& options = "") {
  run_pinned_tool("@gltf-transform/cli", "bin/cli.js",
                  command + " " + shell_quote(in) + " " + shell_quote(out) + " " + options, out);
}

// `gltfpack -i in -o out [options]`.
inline void gltfpack(const std::filesystem::path& in, const std::filesystem::path& out,
                     const std::string& options) {
  run_pinned_tool("gltfpack", "cli.js", "-i " + shell_quote(in) + " -o " + shell_quote(out) + " " + options, out);
}

}  // namespace tangible::test
