// VRM all the way (issue 26, item 5): a take on the generated VRM avatars (assets/dancer_vrm{1,0}.vrm)
// exported into the .vrm (still a VRM: the VRM extension passes through untouched) and as VRM Animation
// (.vrma), both with 0 errors from the Khronos validator; then a real consumer, @pixiv/three-vrm and
// @pixiv/three-vrm-animation in node (tests/vrm/vrm_pose.mjs), plays both, and every human bone's raw local
// rotation at three take times matches ours.
#include "io/vrm_animation_export.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>

#include "core/live/recorder.h"
#include "gltf_validator_support.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_document.h"
#include "io/gltf_import.h"
#include "io/vrm_expressions.h"
#include "io/vrm_humanoid.h"
#include "test_support.h"

using namespace tangible;
using nlohmann::json;

namespace {

std::filesystem::path vrm_asset(const char* name) {
  return test::source_dir() / "assets" / (std::string(name) + ".vrm");
}

// A take of every joint swinging about its own axis (different per joint), the root drifting: full keys at
// 20 Hz for 2 s.
Take vrm_swing_take(const Skeleton& s) {
  Take t;
  t.name = "swing";
  t.joint_count = s.joint_count();
  t.root_count = static_cast<int>(s.roots().size());
  for (int k = 0; k <= 40; ++k) {
    TakeKey key;
    key.time = 0.05 * k;
    for (int j = 0; j < s.joint_count(); ++j) {
      const Eigen::Vector3d axis =
          Eigen::Vector3d(std::sin(1.0 + j), std::cos(2.0 * j), 0.5 + 0.3 * std::sin(j)).normalized();
      const double angle = (25.0 + j) * std::numbers::pi / 180.0 * std::sin(2.0 * key.time + 0.3 * j);
      key.rotations.push_back(s.default_local[j].rotation *
                              Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)));
    }
    for (int r : s.roots())
      key.root_translations.push_back(s.default_local[r].translation +
                                      Eigen::Vector3d(0.1 * key.time, 0.02 * std::sin(3 * key.time), 0));
    t.keys.push_back(key);
  }
  return t;
}

json vrm_json_of(const std::filesystem::path& p) {
  auto doc = io::load_gltf_document(p.string());
  REQUIRE(doc);
  return doc->json;
}

bool have_three_vrm() {
  const auto m = test::source_dir() / "tests/vrm/node_modules";
  return std::filesystem::exists(m / "three") && std::filesystem::exists(m / "@pixiv/three-vrm") &&
         std::filesystem::exists(m / "@pixiv/three-vrm-animation");
}

std::string run_capture(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  std::array<char, 65536> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  *status = pclose(p);
  return out;
}

}  // namespace

TEST_CASE("a VRM Animation export refuses a character that is not a humanoid, and an empty take",
          "[io][vrm]") {
  auto rig = io::import_gltf((test::source_dir() / "assets/horse.glb").string());
  REQUIRE(rig);
  const auto dir = test::scratch_dir("vrma_refuse");
  Take take = vrm_swing_take(rig->skeleton);
  rig->humanoid = HumanoidMap{};
  auto r = io::export_vrm_animation(*rig, take, (dir / "t.vrma").string());
  REQUIRE_FALSE(r);
  CHECK(r.error() == "t.vrma: the character is not a humanoid (no humanoid map)");
  auto vrm = io::import_gltf(vrm_asset("dancer_vrm1").string());
  REQUIRE(vrm);
  Take empty;
  empty.name = "nothing";
  r = io::export_vrm_animation(*vrm, empty, (dir / "t.vrma").string());
  REQUIRE_FALSE(r);
  CHECK(r.error() == "t.vrma: take 'nothing' has no keys");
  CHECK_FALSE(std::filesystem::exists(dir / "t.vrma"));
}

TEST_CASE("a take exported into a .vrm keeps the VRM extension untouched and passes the validator",
          "[io][vrm][validator]") {
  for (const char* name : {"dancer_vrm1", "dancer_vrm0"}) {
    INFO(name);
    auto rig = io::import_gltf(vrm_asset(name).string());
    REQUIRE(rig);
    const auto dir = test::scratch_dir(std::string("vrm_take_") + name);
    const auto out = dir / "take.vrm";
    auto rep = io::export_gltf_with_takes(*rig, {vrm_swing_take(rig->skeleton)}, out.string());
    REQUIRE(rep);
    const json before = vrm_json_of(vrm_asset(name)), after = vrm_json_of(out);
    const std::string ext = std::string(name) == "dancer_vrm0" ? "VRM" : "VRMC_vrm";
    REQUIRE(after.contains("extensions"));
    CHECK(after["extensions"] == before["extensions"]);
    CHECK(after["extensionsUsed"] == before["extensionsUsed"]);
    CHECK(after["animations"].size() == 1);
    auto back = io::import_gltf(out.string());
    REQUIRE(back);
    CHECK(back->humanoid.source == rig->humanoid.source);
    CHECK(back->humanoid.joints == rig->humanoid.joints);
    test::check_gltf_validator_clean(out);
  }
}

TEST_CASE("a take exports as VRM Animation: humanoid map, rotation channels, validator clean",
          "[io][vrm][validator]") {
  auto rig = io::import_gltf(vrm_asset("dancer_vrm1").string());
  REQUIRE(rig);
  const auto dir = test::scratch_dir("vrma_export");
  const auto out = dir / "take.vrma";
  auto rep = io::export_vrm_animation(*rig, vrm_swing_take(rig->skeleton), out.string());
  REQUIRE(rep);
  CHECK(rep->bones == 22);
  CHECK(rep->keys == 41);
  CHECK(rep->channels == 23);  // 22 rotations and the hips' translation
  const json doc = vrm_json_of(out);
  const json& bones = doc["extensions"]["VRMC_vrm_animation"]["humanoid"]["humanBones"];
  CHECK(doc["extensions"]["VRMC_vrm_animation"]["specVersion"] == "1.0");
  CHECK(bones.size() == 22);
  REQUIRE(bones.contains("hips"));
  int rotations = 0;
  for (const json& c : doc["animations"][0]["channels"]) rotations += c["target"]["path"] == "rotation";
  CHECK(rotations == 22);
  // At rest every node of the file has the identity rotation (the normalized humanoid space).
  for (const json& n : doc["nodes"]) CHECK_FALSE(n.contains("rotation"));
  test::check_gltf_validator_clean(out);
}

TEST_CASE("three-vrm plays our .vrma and our .vrm take with the bone rotations we recorded",
          "[io][vrm][three-vrm]") {
  if (std::system("node --version > /dev/null 2>&1") != 0 || !have_three_vrm())
    TANGIBLE_SKIP(
        "node or tests/vrm/node_modules (three, @pixiv/three-vrm, @pixiv/three-vrm-animation) missing: "
        "run npm install in tests/vrm");
  for (const char* name : {"dancer_vrm1", "dancer_vrm0"}) {
    INFO(name);
    auto rig = io::import_gltf(vrm_asset(name).string());
    REQUIRE(rig);
    const Skeleton& s = rig->skeleton;
    const Take take = vrm_swing_take(s);
    const auto dir = test::scratch_dir(std::string("vrm_three_") + name);
    REQUIRE(io::export_gltf_with_takes(*rig, {take}, (dir / "take.vrm").string()));
    REQUIRE(io::export_vrm_animation(*rig, take, (dir / "take.vrma").string()));
    // Keyframe-reduced at 0.1 degrees: three-vrm's bones stay within the tolerance.
    io::VrmAnimationExportOptions reduced;
    reduced.reduction_tolerance_degrees = 0.1;
    auto rep = io::export_vrm_animation(*rig, take, (dir / "reduced.vrma").string(), reduced);
    REQUIRE(rep);
    CHECK(rep->keys_written < static_cast<long long>(rep->keys) * rep->channels);
    CHECK(rep->max_rotation_error_degrees <= 0.1);
    const std::array<double, 3> times = {0.35, 1.0, 1.725};  // on a key, and between keys
    // Worst bone rotation error (degrees) of three-vrm playing `vrma` on the avatar, and of the .vrm's clip.
    auto three_vrm_worst = [&](const std::filesystem::path& vrma, double* worst_clip) {
      int status = -1;
      const std::string output =
          run_capture("node '" + (test::source_dir() / "tests/vrm/vrm_pose.mjs").string() + "' '" +
                          (dir / "take.vrm").string() + "' '" + vrma.string() + "' 0.35 1.0 1.725",
                      &status);
      INFO(output);
      REQUIRE(status == 0);
      const json result = json::parse(output);
      CHECK(result["meta_version"] == (std::string(name) == "dancer_vrm0" ? "0" : "1"));
      REQUIRE(result["bones"].size() == 22);
      double worst_vrma = 0;
      *worst_clip = 0;
      for (size_t k = 0; k < times.size(); ++k) {
        std::vector<Eigen::Quaterniond> ours;
        std::vector<Eigen::Vector3d> roots;
        sample_take(take, times[k], ours, roots);
        for (const auto& bone_name : result["bones"]) {
          const int bone = io::vrm_bone_from_name(bone_name.get<std::string>(), false);
          REQUIRE(bone >= 0);
          const int joint = rig->humanoid.joints[bone];
          REQUIRE(joint >= 0);
          auto q_of = [](const json& a) { return Eigen::Quaterniond(a[3], a[0], a[1], a[2]); };
          const double vrma_deg =
              quat_angle(q_of(result["vrma"][k][bone_name.get<std::string>()]), ours[joint].normalized()) *
              180 / std::numbers::pi;
          const double clip_deg =
              quat_angle(q_of(result["clip"][k][bone_name.get<std::string>()]), ours[joint].normalized()) *
              180 / std::numbers::pi;
          worst_vrma = std::max(worst_vrma, vrma_deg);
          *worst_clip = std::max(*worst_clip, clip_deg);
        }
      }
      return worst_vrma;
    };
    double worst_clip = 0, unused = 0;
    const double worst_vrma = three_vrm_worst(dir / "take.vrma", &worst_clip);
    const double worst_reduced = three_vrm_worst(dir / "reduced.vrma", &unused);
    INFO("worst .vrma " << worst_vrma << " deg, reduced " << worst_reduced << " deg, .vrm clip " << worst_clip
                        << " deg");
    CHECK(worst_vrma < 0.05);
    CHECK(worst_reduced < 0.1 + 0.01);
    CHECK(worst_clip < 0.05);
    std::printf(
        "%s: three-vrm vs ours over 22 bones x 3 times: .vrma worst %.4f deg, reduced .vrma (%lld of %d "
        "keys, "
        "0.1 deg) %.4f deg, .vrm clip worst %.4f deg\n",
        name, worst_vrma, rep->keys_written, rep->keys * rep->channels, worst_reduced, worst_clip);
  }
}

TEST_CASE("a take that drives an expression's blend shape writes it into the .vrma, and three-vrm plays it back",
          "[io][vrm][three-vrm][validator]") {
  for (const char* name : {"dancer_vrm1", "dancer_vrm0"}) {
    INFO(name);
    auto rig = io::import_gltf(vrm_asset(name).string());
    REQUIRE(rig);
    // The blend shape that is the whole of the expression "aa" (VRM 0.x: the preset "a").
    auto expressions = io::read_vrm_expressions(vrm_json_of(vrm_asset(name)), rig->mesh.morphs, name);
    REQUIRE(expressions);
    int aa = -1;
    for (const io::VrmExpression& e : *expressions)
      if ((e.name == "aa" || e.name == "a") && e.channels.size() == 1) aa = e.channels[0].first;
    REQUIRE(aa >= 0);
    Take take = vrm_swing_take(rig->skeleton);
    const auto dir = test::scratch_dir(std::string("vrma_expressions_") + name);
    // Without weights: no expressions (the existing bone channels only).
    auto plain = io::export_vrm_animation(*rig, take, (dir / "plain.vrma").string());
    REQUIRE(plain);
    CHECK(plain->expressions == 0);
    CHECK_FALSE(vrm_json_of(dir / "plain.vrma")["extensions"]["VRMC_vrm_animation"].contains("expressions"));
    // "aa" opens and closes; "happy" stays 0 (not driven: not written).
    take.morph_count = rig->mesh.morph_channel_count();
    for (TakeKey& key : take.keys) {
      key.weights.assign(take.morph_count, 0.0f);
      key.weights[aa] = static_cast<float>(0.5 - 0.5 * std::cos(3.0 * key.time));
    }
    const auto out = dir / "take.vrma";
    auto rep = io::export_vrm_animation(*rig, take, out.string());
    REQUIRE(rep);
    CHECK(rep->expressions == 1);
    CHECK(rep->channels == 24);  // 22 rotations, the hips' translation, aa
    const json doc = vrm_json_of(out);
    const json& ext = doc["extensions"]["VRMC_vrm_animation"];
    REQUIRE(ext.contains("expressions"));
    CHECK(ext["expressions"]["preset"].size() == 1);
    REQUIRE(ext["expressions"]["preset"].contains("aa"));
    const int node = ext["expressions"]["preset"]["aa"]["node"];
    int on_node = 0;
    for (const json& c : doc["animations"][0]["channels"])
      on_node += c["target"]["node"] == node && c["target"]["path"] == "translation";
    CHECK(on_node == 1);
    test::check_gltf_validator_clean(out);

    if (std::system("node --version > /dev/null 2>&1") != 0 || !have_three_vrm()) continue;  // checked above
    REQUIRE(io::export_gltf_with_takes(*rig, {take}, (dir / "take.vrm").string()));
    int status = -1;
    const std::string output =
        run_capture("node '" + (test::source_dir() / "tests/vrm/vrm_pose.mjs").string() + "' '" +
                        (dir / "take.vrm").string() + "' '" + out.string() + "' 0.35 1.0 1.725",
                    &status);
    INFO(output);
    REQUIRE(status == 0);
    const json result = json::parse(output);
    double worst = 0;
    for (size_t k = 0; k < 3; ++k) {
      const double t = result["times"][k];
      std::vector<Eigen::Quaterniond> r;
      std::vector<Eigen::Vector3d> roots;
      std::vector<float> weights(take.morph_count, 0.0f);
      sample_take(take, t, r, roots, &weights);
      REQUIRE(result["expressions"][k].contains("aa"));
      worst = std::max(worst, std::abs(double(result["expressions"][k]["aa"]) - weights[aa]));
      CHECK(double(result["expressions"][k]["happy"]) == 0.0);
    }
    CHECK(worst < 1e-4);
    std::printf("%s: three-vrm's aa vs ours at 3 times: worst %.2e\n", name, worst);
  }
}
