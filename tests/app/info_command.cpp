// `tangible info` as a user runs it: counts on a corpus model, one line on stderr and a non-zero exit for
// every bad input, usage errors for unknown options.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include "../io/gltf_bad_inputs.h"  // the corpus' bad inputs, shared with the importer's tests
#include "test_support.h"

namespace {

struct Output {
  int status = -1;
  std::string out, err;
};

// Runs `tangible info ARGS`; stderr goes through a file in a scratch folder of this process (ctest runs the
// test cases of this file in parallel, and a shared folder was wiped by one case under another).
Output run_info(const std::string& args) {
  static const auto dir = tangible::test::scratch_dir("info_command_" + std::to_string(::getpid()));
  const std::string exe = std::string(TANGIBLE_BINARY_DIR) + "/app/tangible";
  REQUIRE(std::filesystem::exists(exe));
  const std::string cmd = "'" + exe + "' info " + args + " 2>'" + (dir / "err.txt").string() + "'";
  Output o;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  o.status = pclose(p);
  std::ifstream e(dir / "err.txt");
  std::stringstream ss;
  ss << e.rdbuf();
  o.err = ss.str();
  return o;
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("tangible info: unknown options and a missing file are usage errors", "[info_command]") {
  CHECK(run_info("--bogus x.glb").status != 0);
  CHECK(run_info("").status != 0);
  const Output o = run_info(q(tangible::test::scratch_dir("info_nofile") / "none.glb"));
  CHECK(o.status != 0);
  CHECK(o.err.find("none.glb: cannot read file") != std::string::npos);
}

TEST_CASE("tangible info: each bad input gives one line on stderr and a non-zero exit", "[info_command][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(tangible::test::corpus_dir() / "bad-inputs")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    const std::string rel = std::filesystem::relative(entry.path(), tangible::test::corpus_dir() / "bad-inputs").string();
    if (std::any_of(std::begin(tangible::test::kOpeningInputs), std::end(tangible::test::kOpeningInputs),
                    [&](const tangible::test::OpeningInput& good) { return rel == good.path; }))
      continue;  // valid (odd, or compressed and kept there for history): opens
    ++files;
    const Output o = run_info(q(entry.path()));
    INFO(entry.path() << "\nstderr: " << o.err);
    CHECK(o.status != 0);
    CHECK(o.out.empty());
    REQUIRE(!o.err.empty());
    CHECK(o.err.find('\n') == o.err.size() - 1);  // exactly one line
    CHECK(o.err.find(entry.path().filename().string() + ": ") != std::string::npos);
  }
  CHECK(files == static_cast<int>(std::size(tangible::test::kBadInputs)));
}

TEST_CASE("tangible info --json: counts of a corpus model", "[info_command][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const Output o = run_info("--json " + q(tangible::test::corpus_dir() / "QuaterniusHorse/Horse.glb"));
  REQUIRE(o.status == 0);
  const nlohmann::json j = nlohmann::json::parse(o.out);
  CHECK(j["joints"] == 50);
  CHECK(j["deforming"] == 45);
  CHECK(j["control"] == 5);
  CHECK(j["roots"].size() == 5);
  CHECK(j["triangles"] == 2182);
  CHECK(j["clips"].size() == 13);
  CHECK(j["sample_poses"].get<int>() > 0);
  const Output text = run_info(q(tangible::test::corpus_dir() / "RobotExpressive/RobotExpressive.glb"));
  REQUIRE(text.status == 0);
  CHECK(text.out.find("joints        43 (36 deforming, 7 control)") != std::string::npos);
  CHECK(text.out.find("752 vertices with renormalised weights") != std::string::npos);
}

TEST_CASE("tangible info: blend shapes of a skinned and of a morph-only character", "[info_command][morph][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const auto corpus = tangible::test::corpus_dir();
  const Output robot = run_info(q(corpus / "RobotExpressive/RobotExpressive.glb") + " --json");
  REQUIRE(robot.status == 0);
  const auto j = nlohmann::json::parse(robot.out);
  CHECK(j["morph_only"] == false);
  std::vector<std::string> names;
  for (const auto& g : j["blend_shapes"])
    for (const auto& t : g["targets"]) names.push_back(t["name"]);
  CHECK(std::find(names.begin(), names.end(), "Angry") != names.end());
  CHECK(std::find(names.begin(), names.end(), "Surprised") != names.end());
  CHECK(std::find(names.begin(), names.end(), "Sad") != names.end());

  const Output cube = run_info(q(corpus / "bad-inputs/AnimatedMorphCube_noskin/AnimatedMorphCube.glb"));
  INFO(cube.err);
  REQUIRE(cube.status == 0);
  CHECK(cube.out.find("blend shapes  2 on 1 mesh (no skin") != std::string::npos);
  CHECK(cube.out.find("(animates blend shapes)") != std::string::npos);
}
