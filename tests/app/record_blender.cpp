// A real client reads the exported take: Blender 3.4 (headless) imports the file and finds the take as an
// action whose rotation curves (each at its own times) have the expected number of keyframes. Skipped with a WARN where blender
// is not installed (the test command does not install it: ~640 MB).
#include <cstdlib>
#include <fstream>

#include "blender_support.h"
#include "record_support.h"

using namespace tangible;

TEST_CASE("Blender imports the recorded take as an action with every keyframe", "[record][blender]") {
  if (!test::have_blender()) {
    TANGIBLE_SKIP("blender is not installed (Debian package blender 3.4 + python3-numpy)");
  }
  REQUIRE(std::filesystem::exists(test::tangible_exe()));
  const auto dir = test::scratch_dir("record_blender");
  const auto rig = test::source_dir() / "assets/dragon.glb";
  const auto plan = dir / "plan.json";
  const auto out = dir / "take.glb";
  auto reduce =
      test::run_tangible("reduce " + test::quote(rig) + " --max-samples 8 -q -o " + test::quote(plan));
  INFO(reduce.output);
  REQUIRE(reduce.status == 0);
  // 3 s at 50 Hz, every key: each channel keyed at its own times, 150 or 151 keys (a driven bone at its
  // part's samples, the other bones every 20 ms of the take).
  std::string args = "record " + test::quote(rig) + " --plan " + test::quote(plan);
  args += " --simulate --seconds 3 --reduce 0 --take-name BlenderTake -o " + test::quote(out);
  auto rec = test::run_tangible(args);
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  REQUIRE(rec.output.find("keys from 15") != std::string::npos);  // "part J1: 150 keys from 150 DATA messages"

  const test::BlenderRun run = test::run_blender_script(dir, R"PY(
path, expected = sys.argv[sys.argv.index("--") + 1], int(sys.argv[sys.argv.index("--") + 2])
bpy.ops.import_scene.gltf(filepath=path)
names = [a.name for a in bpy.data.actions]
print("actions:", names)
takes = [a for a in bpy.data.actions if a.name.startswith("BlenderTake")]
if not takes:
    sys.exit("no action named BlenderTake")
rot = [fc for fc in takes[0].fcurves if fc.data_path.endswith("rotation_quaternion")]
counts = sorted(set(len(fc.keyframe_points) for fc in rot))
print("rotation fcurves:", len(rot), "keyframe counts:", counts)
if not rot or counts[0] < expected - 2 or counts[-1] > expected:
    sys.exit("expected %d keyframes (or one or two fewer) on every rotation curve, got %s" % (expected, counts))
print("BLENDER-OK")
)PY",
                                                          test::quote(out) + " 151");
  INFO(run.output);
  CHECK(run.status == 0);
  CHECK(run.output.find("BLENDER-OK") != std::string::npos);
}
