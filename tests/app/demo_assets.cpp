// The bundled creatures in assets/: a fresh run of tangible_generate reproduces them byte for byte, the
// Khronos glTF-Validator reports no errors, and our importer finds the joints, mesh and clips of each.
#include <array>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sys/wait.h>
#include <numbers>

#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

struct Expected {
  const char* name;
  int joints;                      // target joint count (deforming joints within 10%)
  std::vector<std::string> clips;  // clip names, in order
  std::set<std::string> loops;     // clips whose last key repeats the first
};

const std::vector<Expected>& creatures() {
  static const std::vector<Expected> list = {
      {"dragon", 110, {"fly", "walk", "roar", "tail-swipe"}, {"fly", "walk"}},
      {"scorpion", 62, {"walk", "attack", "defend"}, {"walk"}},
      {"horse", 29, {"walk", "gallop", "rear-up"}, {"walk", "gallop"}},
      {"dancer", 22, {"walk", "wave", "dance"}, {"walk", "dance"}},
  };
  return list;
}

std::vector<char> read_bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(f), {});
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::filesystem::path asset(const char* name) { return test::source_dir() / "assets" / (std::string(name) + ".glb"); }

}  // namespace

TEST_CASE("tangible_generate reproduces the committed creatures byte for byte", "[assets]") {
  const std::filesystem::path generator = std::filesystem::path(TANGIBLE_BINARY_DIR) / "assets/generator/tangible_generate";
  REQUIRE(std::filesystem::exists(generator));
  const auto dir = test::scratch_dir("demo_assets_regenerate");
  REQUIRE(run("'" + generator.string() + "' '" + dir.string() + "' > '" + (dir / "log.txt").string() + "'") == 0);
  for (const Expected& e : creatures()) {
    INFO(e.name << ": run `cmake --build <build> --target generate_assets` and commit assets/ after changing the generator");
    const auto committed = read_bytes(asset(e.name));
    const auto fresh = read_bytes(dir / (std::string(e.name) + ".glb"));
    REQUIRE(!fresh.empty());
    REQUIRE(fresh.size() == committed.size());
    REQUIRE(fresh == committed);
  }
}

TEST_CASE("the creatures pass the Khronos glTF-Validator with no errors", "[assets][validator]") {
  const auto modules = test::source_dir() / "tests/validator/node_modules/gltf-validator";
  if (run("node --version > /dev/null 2>&1") != 0 || !std::filesystem::exists(modules)) {
    TANGIBLE_SKIP("node or " << modules << " missing (run npm install in tests/validator)");
  }
  const auto script = test::source_dir() / "tests/validator/validate.js";
  for (const Expected& e : creatures()) {
    INFO(e.name);
    REQUIRE(run("node '" + script.string() + "' '" + asset(e.name).string() + "'") == 0);
  }
}

TEST_CASE("the creatures import with their joints, a skinned mesh and their clips", "[assets]") {
  for (const Expected& e : creatures()) {
    INFO(e.name);
    REQUIRE(std::filesystem::file_size(asset(e.name)) < 2u * 1024 * 1024);
    auto rig = io::import_gltf(asset(e.name).string());
    INFO(rig.error());
    REQUIRE(rig.ok());
    const Skeleton& s = rig->skeleton;
    int deforming = 0;
    for (uint8_t d : s.deforming) deforming += d;
    REQUIRE(std::abs(deforming - e.joints) <= e.joints / 10);
    REQUIRE(std::abs(s.joint_count() - e.joints) <= e.joints / 10);

    const SkinnedMesh& m = rig->mesh;
    REQUIRE(m.triangle_count() >= 3000);
    REQUIRE(m.triangle_count() <= 30000);
    REQUIRE(m.parts.size() >= 3);  // a material per body part
    for (int v = 0; v < m.vertex_count(); ++v) {
      int influences = 0;
      double sum = 0;
      for (int k = 0; k < kMaxInfluences; ++k) {
        influences += m.weights(v, k) > 0;
        sum += m.weights(v, k);
      }
      REQUIRE(influences >= 1);
      REQUIRE(influences <= 4);
      REQUIRE(std::abs(sum - 1.0) < 1e-5);
      REQUIRE(std::abs(m.normals.row(v).norm() - 1.0f) < 1e-4f);
    }

    REQUIRE(rig->clips.size() == e.clips.size());
    for (size_t c = 0; c < e.clips.size(); ++c) {
      REQUIRE(rig->clips[c].name == e.clips[c]);
      REQUIRE(rig->clips[c].key_times.size() >= 4);
      REQUIRE(rig->clips[c].key_times.size() <= 12);
    }
    REQUIRE(rig->clips.size() >= 3);
  }
}

// Joints stay within a sensible range of their bind pose (no joint turns by more than 130 degrees), and
// cyclic clips end where they start so that they loop without a jump.
TEST_CASE("the creatures' clips stay in range and loops close", "[assets]") {
  for (const Expected& e : creatures()) {
    auto rig = io::import_gltf(asset(e.name).string());
    REQUIRE(rig.ok());
    for (const Clip& clip : rig->clips) {
      INFO(e.name << " " << clip.name);
      for (const Track& t : clip.tracks) {
        INFO("joint " << rig->skeleton.names[t.joint]);
        if (t.path == TrackPath::kRotation)
          for (const Eigen::Vector4d& q : t.values)
            REQUIRE(quat_angle(Eigen::Quaterniond(q), rig->skeleton.bind_local[t.joint].rotation) < 130.0 * std::numbers::pi / 180.0);
        if (e.loops.count(clip.name)) REQUIRE((t.values.front() - t.values.back()).norm() < 1e-6);
      }
    }
  }
}

// Every edge of the surface is shared by exactly two triangles of the same mesh part or across parts:
// the body and the membranes are closed (checked on the positions, since parts duplicate seam vertices).
TEST_CASE("the creatures' surfaces are closed", "[assets]") {
  for (const Expected& e : creatures()) {
    INFO(e.name);
    auto rig = io::import_gltf(asset(e.name).string());
    REQUIRE(rig.ok());
    const SkinnedMesh& m = rig->mesh;
    // Weld equal positions, then count directed edges: a closed, consistently oriented surface has each
    // directed edge once and its reverse once.
    std::map<std::array<float, 3>, int> weld;
    std::vector<int> id(m.vertex_count());
    for (int v = 0; v < m.vertex_count(); ++v) {
      const std::array<float, 3> key{m.positions(v, 0), m.positions(v, 1), m.positions(v, 2)};
      id[v] = weld.emplace(key, static_cast<int>(weld.size())).first->second;
    }
    std::map<std::pair<int, int>, int> edges;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        const int a = id[m.indices[t + k]], b = id[m.indices[t + (k + 1) % 3]];
        if (a != b) ++edges[{a, b}];
      }
    int open = 0;
    for (const auto& [edge, count] : edges) {
      auto reverse = edges.find({edge.second, edge.first});
      if (reverse == edges.end() || reverse->second != count) ++open;
    }
    REQUIRE(open == 0);
  }
}
