// The bundled creatures in assets/: a fresh run of tangible_generate reproduces them byte for byte, the
// Khronos glTF-Validator reports no errors, and our importer finds the joints, mesh and clips of each; the
// face's blend shapes, their clips, and the joint-to-weights mapping its head proposes (issue 18).
#include <array>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sys/wait.h>
#include <numbers>

#include "core/device/morph_mapping.h"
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
      {"face", 5, {"expressions", "talk", "look-around"}, {"expressions", "talk", "look-around"}},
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

// The face: one morph group with the paper's four expressions, in order, moving the head only; normal
// offsets where the surface bends; the two expression clips animate them, the third does not.
TEST_CASE("the face has four named expression targets on its head and clips that animate them", "[assets][morph]") {
  auto rig = io::import_gltf(asset("face").string());
  INFO(rig.error());
  REQUIRE(rig.ok());
  const SkinnedMesh& m = rig->mesh;
  REQUIRE(m.morphs.size() == 1);
  const MorphGroup& g = m.morphs[0];
  REQUIRE(g.targets.size() == 4);
  const char* names[4] = {"smile", "frown", "mouth open", "brows up"};
  const int head = rig->skeleton.find_name("head");
  REQUIRE(head >= 0);
  // Halfway up the neck (world bind space; the neck is the root, the head its child).
  const double neck_y = rig->skeleton.bind_local[0].translation.y();
  const double half_neck = neck_y + 0.5 * rig->skeleton.bind_local[head].translation.y();
  for (size_t k = 0; k < 4; ++k) {
    INFO(names[k]);
    const MorphTarget& t = g.targets[k];
    CHECK(t.name == names[k]);
    REQUIRE(t.position_deltas.rows() == g.vertex_count);
    REQUIRE(t.normal_deltas.rows() == g.vertex_count);
    int moved = 0;
    double largest = 0;
    for (int v = 0; v < g.vertex_count; ++v) {
      const double d = t.position_deltas.row(v).norm();
      largest = std::max(largest, d);
      if (d > 1e-6) {
        ++moved;
        REQUIRE(m.positions(g.first_vertex + v, 1) > half_neck);  // the face moves, the neck and bust do not
      }
    }
    CHECK(moved > 100);               // a region, not a few vertices
    CHECK(moved < g.vertex_count / 3);
    CHECK(largest > 0.01);            // visible: a centimetre or more on a 0.6 m bust
    CHECK(largest < 0.05);
    CHECK(t.normal_deltas.rowwise().norm().maxCoeff() > 0.1);  // the surface turns where it moves
  }
  REQUIRE(rig->clips.size() == 3);
  CHECK(rig->clips[0].weight_tracks.size() == 1);
  CHECK(rig->clips[1].weight_tracks.size() == 1);
  CHECK(rig->clips[2].weight_tracks.empty());
}

// The expression clips key the head from joint angles linear in the weights (assets/generator/face.cpp), as
// the paper's joint would drive the faces: the mapping proposed from the head's angles explains the weights
// (RMS 1.6e-8 in the generator; the file holds floats) and reads like Fig. 15: smile on bend a up (full at
// 16 degrees), frown on bend a down, mouth open on twist (-14), brows on bend b (18), one row each.
TEST_CASE("the face's head proposes a mapping that explains its expression weights", "[assets][morph]") {
  auto rig = io::import_gltf(asset("face").string());
  REQUIRE(rig.ok());
  const int head = rig->skeleton.find_name("head");
  REQUIRE(head >= 0);
  auto fit = propose_morph_mapping(*rig, MorphSource{MorphSourceKind::kPoseJoint, head},
                                   morph_fit_joint_of_skeleton(rig->skeleton, head));
  INFO(fit.error());
  REQUIRE(fit.ok());
  CHECK(fit->fitted);
  CHECK(fit->sample_count >= 15);
  CHECK(fit->rms < 1e-3);
  CHECK(fit->max_error < 1e-2);
  CHECK(fit->mapping.rows.size() == 4);
  auto dominant = [&](int channel) {  // the row of the channel with the steepest slope
    const MorphMappingRow* best = nullptr;
    for (const MorphMappingRow& r : fit->mapping.rows)
      if (r.channel == channel && (!best || std::abs(r.angle_one - r.angle_zero) < std::abs(best->angle_one - best->angle_zero)))
        best = &r;
    REQUIRE(best);
    return *best;
  };
  CHECK(dominant(0).angle == MorphAngle::kBendA);
  CHECK(dominant(0).angle_one > dominant(0).angle_zero);
  CHECK(dominant(1).angle == MorphAngle::kBendA);
  CHECK(dominant(1).angle_one < dominant(1).angle_zero);
  CHECK(dominant(2).angle == MorphAngle::kTwist);
  CHECK(dominant(3).angle == MorphAngle::kBendB);
  const double degree = std::numbers::pi / 180.0;
  CHECK(std::abs(dominant(0).angle_one - dominant(0).angle_zero) == Approx(16 * degree).epsilon(0.01));
  CHECK(std::abs(dominant(2).angle_one - dominant(2).angle_zero) == Approx(14 * degree).epsilon(0.01));
  // A simulated joint at the fitted angles of full smile drives the smile to 1 and the frown to 0.
  const MorphMappingRow smile = dominant(0);
  JointAngles a;
  a.bend_a = smile.angle_one;
  std::vector<float> w(4, 0.0f);
  REQUIRE(evaluate_morph_mapping(fit->mapping, std::span(&a, 1), w).ok());
  CHECK(w[0] > 0.95f);
  CHECK(w[1] == 0.0f);
}
