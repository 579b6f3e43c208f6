// Blender as a real client of our exports: whether it is installed, and running a Python check script in it
// headless. Blender 3.4 (Debian) + numpy: see ../shared/reference/platform-notes.md.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace tangible::test {

inline bool have_blender() { return std::system("command -v blender > /dev/null 2>&1") == 0; }

struct BlenderRun {
  int status = -1;      // the process's exit status (0: the script passed)
  std::string output;   // stdout and stderr
};

// Writes `script` (Python; it starts after the numpy fix below) to `dir`/check.py and runs it in
// `blender -b --factory-startup` with `args` after "--" (already quoted for the shell). The script fails
// with sys.exit("reason"); --python-exit-code makes that a non-zero status.
inline BlenderRun run_blender_script(const std::filesystem::path& dir, const std::string& script,
                                     const std::string& args) {
  const auto file = dir / "check.py";
  std::ofstream(file) << "import sys\nimport numpy\n"
                         "numpy.bool = bool  # Blender 3.4's glTF importer uses numpy.bool, gone from newer numpy\n"
                         "import bpy\n"
                      << script;
  const std::string cmd =
      "blender -b --factory-startup --python-exit-code 1 --python '" + file.string() + "' -- " + args + " 2>&1";
  BlenderRun run;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return run;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) run.output += buf;
  run.status = pclose(p);
  return run;
}

}  // namespace tangible::test
