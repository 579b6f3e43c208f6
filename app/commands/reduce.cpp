// `tangible reduce RIG [--kit KIT] -o PLAN.json`: designs the device for a character and a kit (the
// default kit when --kit is omitted) and writes the plan (docs/plan-format.md). Progress on stderr.
#include <cstdio>
#include <memory>
#include <string>

#include "app/command.h"
#include "core/device/retarget.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/reduction/reduction.h"
#include "app/rig_with_poses.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"
#include "io/plan_json.h"

namespace tangible::app {
namespace {

struct ReduceOptions {
  std::string rig, kit, out, poses;
  int threads = 0, max_samples = 64;
  double max_angle = 60.0;
  bool no_local_search = false, quiet = false;
};

int run_reduce(const ReduceOptions& o) {
  const std::string kit_path = o.kit.empty() ? assets_dir() + "/kits/default.json" : o.kit;
  Result<Kit> kit = io::read_kit(kit_path);
  if (!kit) {
    std::fprintf(stderr, "tangible reduce: %s\n", kit.error().c_str());
    return 1;
  }
  io::ImportOptions io_opts;
  Result<Rig> rig = load_rig_with_poses(o.rig, o.poses, "reduce", io_opts);
  if (!rig) {
    std::fprintf(stderr, "tangible reduce: %s\n", rig.error().c_str());
    return 1;
  }
  ReductionOptions ro;
  ro.threads = o.threads;
  ro.max_samples = o.max_samples;
  ro.max_splitter_angle_deg = o.max_angle;
  ro.local_search = !o.no_local_search;
  if (!o.quiet)
    ro.progress = [](const ReductionProgress& p) {
      std::fprintf(stderr, "\r%-13s %5d / %-5d candidates  error %.6g   ", p.phase.c_str(), p.done, p.total,
                   p.current_error);
      if (p.phase == "done") std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  Result<Plan> plan = reduce(*rig, *kit, ro);
  if (!plan) {
    std::fprintf(stderr, "\ntangible reduce: %s\n", plan.error().c_str());
    return 1;
  }
  const Status st = io::write_plan(*plan, *rig, o.out);
  if (!st) {
    std::fprintf(stderr, "tangible reduce: %s\n", st.error().c_str());
    return 1;
  }
  int splitters = 0;
  for (const PlanPart& p : plan->parts) splitters += p.kind == PartKind::kSplitter;
  const double ratio = plan->error_rigid > 0 ? plan->error_total / plan->error_rigid : 0.0;
  const double pratio = plan->position_error_rigid > 0 ? plan->position_error_total / plan->position_error_rigid : 0.0;
  std::fprintf(stderr,
               "%s: %d joints, %d splitters (kit %s: %d joints); %zu of %d sample poses\n"
               "  objective %.6g (all-rigid %.6g, ratio %.4f); position error %.5f (rigid %.5f, ratio %.4f)\n"
               "  local search gain %.6g; %.2f s\n",
               o.out.c_str(), plan->joint_part_count(), splitters, kit->name.c_str(), kit->joints,
               plan->samples.size(), plan->samples_available, plan->error_total, plan->error_rigid, ratio,
               plan->position_error_total, plan->position_error_rigid, pratio, plan->local_search_gain,
               plan->timings.total_seconds);
  // The pose-space fill live mode and the puppet will use (auto: chosen here from all the samples).
  if (auto rt = make_retarget(*plan, rig->skeleton); rt.ok() && !o.quiet) {
    auto samples = pose_space_samples(*plan, *rt, rig->skeleton, rig->samples);
    std::unique_ptr<PoseInterpolator> fill = make_pose_interpolator(default_pose_interpolator());
    if (samples.ok() && fill && fill->build(*samples))
      std::fprintf(stderr, "  bones without a joint: %s\n", describe_pose_interpolator(*fill).c_str());
  }
  return 0;
}

RegisterCommand register_reduce{{"reduce", "Design the device (joints and splitters) for a character and a kit",
                     [](CLI::App& cmd) -> Runner {
                       auto o = std::make_shared<ReduceOptions>();
                       cmd.add_option("rig", o->rig, "Rigged character (.glb/.gltf)")->required();
                       cmd.add_option("--poses", o->poses, kPosesOptionHelp);
                       cmd.add_option("--kit", o->kit, "Kit file (default: assets/kits/default.json)");
                       cmd.add_option("-o,--output", o->out, "Plan file to write")->required();
                       cmd.add_option("--threads", o->threads, "Worker threads (0 = one per core)");
                       cmd.add_option("--max-samples", o->max_samples, "Sample poses used (0 = all; default 64)");
                       cmd.add_option("--max-angle", o->max_angle, "Splitter outlet filter in degrees (default 60)");
                       cmd.add_flag("--no-local-search", o->no_local_search, "Skip the local search phase");
                       cmd.add_flag("-q,--quiet", o->quiet, "No progress on stderr");
                       return [o] { return run_reduce(*o); };
                     }}};

}  // namespace
}  // namespace tangible::app
