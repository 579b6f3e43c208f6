#include "app/headless_pipeline.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/assets_dir.h"
#include "app/instructions_export.h"
#include "app/live_host.h"
#include "app/output_location.h"
#include "app/rig_with_poses.h"
#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"
#include "io/plan_json.h"
#include "render/offscreen_context.h"

namespace tangible::app {

namespace {
int fail_pipeline(const std::string& what) {
  std::fprintf(stderr, "tangible: %s\n", what.c_str());
  return 1;
}
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::string default_pipeline_out_dir(const std::string& rig) {
  namespace fs = std::filesystem;
  const std::string folder = output_folder_for(rig);
  if (folder.rfind(user_output_root(), 0) == 0) return folder;
  return (fs::path(folder) / (fs::path(rig).stem().string() + "-tangible-out")).string();
}

int run_headless_pipeline(const std::string& rig_path, const std::string& out_dir, const std::string& poses) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return fail_pipeline(out_dir + ": cannot create: " + ec.message());
  const std::string stem = fs::path(rig_path).stem().string();
  const std::string plan_path = (fs::path(out_dir) / (stem + ".plan.json")).string();
  const std::string booklet_dir = (fs::path(out_dir) / "instructions").string();
  const std::string take_path = (fs::path(out_dir) / (stem + "-take.glb")).string();

  // 1. Reduce.
  auto t0 = std::chrono::steady_clock::now();
  std::printf("[1/3] reduce %s with the default kit ...\n", rig_path.c_str());
  std::fflush(stdout);
  auto kit = io::read_kit(assets_dir() + "/kits/default.json");
  if (!kit) return fail_pipeline(kit.error());
  auto rig = load_rig_with_poses(rig_path, poses, "pipeline");
  if (!rig) return fail_pipeline(rig.error());
  auto plan = reduce(*rig, *kit, ReductionOptions{});
  if (!plan) return fail_pipeline(plan.error());
  if (Status s = io::write_plan(*plan, *rig, plan_path); !s) return fail_pipeline(s.error());
  std::printf("      plan: %s (%d joints, %zu parts, error ratio %.3f vs rigid; %.1f s)\n", plan_path.c_str(),
              plan->joint_part_count(), plan->parts.size(),
              plan->error_rigid > 0 ? plan->error_total / plan->error_rigid : 0.0, seconds_since(t0));

  // 2. Instructions booklet (offscreen GL; skipped with a note when no GL is available).
  t0 = std::chrono::steady_clock::now();
  std::printf("[2/3] assembly instructions ...\n");
  std::fflush(stdout);
  auto context = render::OffscreenContext::create();
  if (!context) {
    std::printf("      skipped: no offscreen GL context (%s)\n", context.error().c_str());
  } else {
    auto booklet = export_instructions(*plan, &rig.value(), stem, booklet_dir);
    if (!booklet) return fail_pipeline(booklet.error());
    std::printf("      booklet: %s (%d steps, %d pictures; %.1f s)\n", booklet->index_path.c_str(),
                booklet->steps, booklet->images, seconds_since(t0));
  }

  // 3. Simulated live session, recorded and exported.
  t0 = std::chrono::steady_clock::now();
  std::printf("[3/3] live session with the simulated device (through the plan's sample poses) ...\n");
  std::fflush(stdout);
  SimulatedRecording req;
  req.rig_path = rig_path;
  req.poses = poses;  // the plan's sample poses (said once, at [1/3])
  req.announce_poses = false;
  req.plan_path = plan_path;
  req.out_path = take_path;
  req.take_name = "live take";
  auto rec = record_simulated_session(req);
  if (!rec) return fail_pipeline(rec.error());
  std::printf("      take: %d keys, %.1f s of animation; bound after %.2f simulated s (%.1f s)\n", rec->keys,
              rec->duration, rec->bind_seconds, seconds_since(t0));
  std::printf("      animation: %s (the character with the take added as the glTF animation 'live take')\n",
              rec->out_path.c_str());
  if (!rec->samples_path.empty()) std::printf("      sample times: %s\n", rec->samples_path.c_str());
  std::printf("outputs are in %s\n", fs::absolute(out_dir).string().c_str());
  return 0;
}

}  // namespace tangible::app
