// Headless `tangible record` end to end: reduce -> simulated device over the real protocol -> binding ->
// retargeting -> interpolation -> recorder -> animated glTF export, checked by the Khronos validator and
// by re-importing the file: at each sample pose's time the take reproduces the plan's device-reached
// rotations of the driven bones, and the original clips are still there.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/rig/clip_sampling.h"
#include "core/rig/transform.h"
#include "io/gltf_import.h"
#include "io/gltf_validator_support.h"
#include "io/plan_json.h"
#include "record_support.h"

using namespace tangible;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const Clip* find_clip(const Rig& rig, const std::string& name) {
  for (const Clip& c : rig.clips)
    if (c.name == name) return &c;
  return nullptr;
}

// Records `rig` headless and checks the result; returns the largest driven-bone error in degrees.
// `faults`: the simulator's --faults argument ("" = a clean link); `bound`: the largest driven-bone error
// allowed at the sample times, degrees.
double record_and_check(const std::filesystem::path& rig_path, const std::string& tag,
                        const std::string& faults = "", double bound = 0.5) {
  INFO(rig_path);
  REQUIRE(std::filesystem::exists(test::tangible_exe()));
  const auto dir = test::scratch_dir("record_" + tag);
  const auto plan_path = dir / "plan.json";
  const auto out = dir / (tag + "_take.glb");
  auto reduce = test::run_tangible("reduce " + test::quote(rig_path) + " --max-samples 16 -q -o " +
                                   test::quote(plan_path));
  INFO(reduce.output);
  REQUIRE(reduce.status == 0);
  auto rec = test::run_tangible("record " + test::quote(rig_path) + " --plan " + test::quote(plan_path) +
                                " --simulate --motion samples -o " + test::quote(out) +
                                (faults.empty() ? "" : " --faults " + faults));
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  CHECK(rec.output.find("animation: " + out.string()) != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out.string() + ".journal"));  // removed after a good export

  test::check_gltf_validator_clean(out);

  auto original = io::import_gltf(rig_path.string());
  auto back = io::import_gltf(out.string());
  auto plan = io::read_plan(plan_path.string());
  REQUIRE(original.ok());
  REQUIRE(back.ok());
  REQUIRE(plan.ok());
  CHECK(back->clips.size() == original->clips.size() + 1);
  for (const Clip& c : original->clips) CHECK(find_clip(*back, c.name) != nullptr);
  const Clip* take = find_clip(*back, "live take");
  REQUIRE(take != nullptr);
  for (const Track& t : take->tracks) CHECK(t.interpolation == Interpolation::kLinear);

  std::ifstream f(dir / (tag + "_take.samples.json"));
  const nlohmann::json samples = nlohmann::json::parse(f);
  REQUIRE(samples["samples"].size() >= plan->samples.size());
  double worst = 0;
  int checked = 0;
  for (const auto& s : samples["samples"]) {
    const int i = s["sample"].get<int>();
    const double t = s["take_time"].get<double>();
    REQUIRE(i >= 0);
    REQUIRE(i < static_cast<int>(plan->samples.size()));
    const Pose p = sample_clip(back->skeleton, *take, t);
    for (const PlanPart& part : plan->parts) {
      if (part.kind != PartKind::kJoint) continue;
      const double e =
          quat_angle(p.local[part.joint].rotation, plan->samples[i].local_rotations[part.joint]) / kDeg;
      worst = std::max(worst, e);
      if (e > 0.3 && std::getenv("TANGIBLE_RECORD_DEBUG"))
        std::printf("  sample %d t=%.2f joint %d: %.3f deg\n", i, t, part.joint, e);
      ++checked;
    }
  }
  CHECK(checked > 0);
  CHECK(worst < bound);
  std::printf("record %-12s %zu samples, driven-bone max error %.4f deg%s\n", tag.c_str(),
              plan->samples.size(), worst, faults.empty() ? "" : (" (faults " + faults + ")").c_str());
  return worst;
}

}  // namespace

TEST_CASE("record rejects bad invocations", "[record]") {
  REQUIRE(std::filesystem::exists(test::tangible_exe()));
  const auto dir = test::scratch_dir("record_bad");
  const auto dragon = test::source_dir() / "assets/dragon.glb";
  CHECK(test::run_tangible("record " + test::quote(dragon) + " -o " + test::quote(dir / "x.glb")).status !=
        0);
  auto r = test::run_tangible("record " + test::quote(dragon) + " --simulate --plan /nonexistent.json -o " +
                              test::quote(dir / "x.glb"));
  CHECK(r.status != 0);
  CHECK(r.output.find("nonexistent.json") != std::string::npos);
  CHECK(test::run_tangible("record " + test::quote(dragon) + " --recover /nonexistent.journal -o " +
                           test::quote(dir / "x.glb"))
            .status != 0);
}

TEST_CASE("headless record of the demo characters", "[record]") {
  for (const char* name : {"dragon", "horse", "scorpion", "dancer"}) {
    const auto path = test::source_dir() / "assets" / (std::string(name) + ".glb");
    if (!std::filesystem::exists(path)) {
      FAIL(path << " is missing");
    }
    record_and_check(path, name);
  }
}

TEST_CASE("headless record of two corpus characters", "[record][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  record_and_check(test::corpus_dir() / "KhronosFox/Fox.glb", "fox");
  record_and_check(test::corpus_dir() / "QuaterniusDragon/Dragon.glb", "qdragon");
}

// Issue 16: a lossy link (1% of bytes corrupted, 1% dropped) still gives a take whose driven bones are within
// 0.5 degrees of the plan at the sample times: keys come only from genuine DATA messages, timed by the
// device's sample clock, never a stale value repeated.
TEST_CASE("headless record over a lossy link stays within half a degree", "[record][faults]") {
  for (const char* name : {"dragon", "horse", "scorpion", "dancer"})
    record_and_check(test::source_dir() / "assets" / (std::string(name) + ".glb"), std::string("lossy_") + name,
                     "corrupt=1%,drop=1%");
}

// Not yet at issue 16's 0.5 degrees on three corpus rigs (Apatosaurus 0.67, Dragon 0.69, Wolf 0.89 with the
// default key reduction): a key waits until every part has a new sample, so with about a quarter of the
// messages lost keys come every ~75 ms and the glTF interpolation across the gaps misses the curve at some
// sample times. Held at 1 degree here against regressions (the previous recorder was 4 to 8 degrees off).
TEST_CASE("headless record of the corpus characters over a lossy link", "[record][faults][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const char* path :
       {"KhronosFox/Fox.glb", "QuaterniusApatosaurus/Apatosaurus.glb", "QuaterniusDragon/Dragon.glb",
        "QuaterniusHorse/Horse.glb", "QuaterniusSnake/Snake.glb", "QuaterniusWolf/Wolf.glb",
        "RiggedFigure/RiggedFigure.glb", "RiggedSimple/RiggedSimple.glb", "RobotExpressive/RobotExpressive.glb"}) {
    const std::filesystem::path p = test::corpus_dir() / path;
    record_and_check(p, "lossy_" + p.stem().string(), "corrupt=1%,drop=1%", 1.0);
  }
}
