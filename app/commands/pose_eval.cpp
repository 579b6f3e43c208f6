// `tangible pose-eval RIG PLAN [--json]`: the paper's posing task, automated (issue 14). For every plan
// sample, leave-one-out: the puppet's effectors are given the held-out pose's world positions, the device
// IK (with and without the pose-space fill) and a generic IK over every deforming bone solve for them from
// the bind pose, and the plan's position error of each result is reported (core/puppet/puppet_evaluation.h).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/command.h"
#include "app/rig_with_poses.h"
#include "app/rig_and_plan.h"
#include "core/puppet/puppet_evaluation.h"

namespace tangible::app {
namespace {

struct PoseEvalCommandOptions {
  std::string rig, plan, poses;
  bool json = false;
};

nlohmann::ordered_json pose_eval_json(const PoseEvalCommandOptions& o, const PoseEvalResult& r) {
  nlohmann::ordered_json j;
  j["rig"] = o.rig;
  j["plan"] = o.plan;
  j["metric"] = "RMS joint-position error over deforming joints / bind diagonal (roots from the sample)";
  j["method"] = r.method;
  j["effectors"] = r.effectors;
  j["device_joints"] = r.device_joints;
  j["free_bones"] = r.free_bones;
  j["choice"] = {{"displacement_weight", r.choice.options.displacement_weight},
                 {"limit_weight", r.choice.options.limit_weight},
                 {"example_starts", r.choice.options.example_starts},
                 {"loo_error", r.choice.loo_error},
                 {"measured", r.choice.measured},
                 {"cpu_seconds", r.choice_seconds}};
  nlohmann::ordered_json samples = nlohmann::ordered_json::array();
  for (const PoseEvalSample& s : r.samples)
    samples.push_back({{"clip", s.clip_name},
                       {"time", s.time},
                       {"start", s.start},
                       {"ik", s.ik},
                       {"ik_fill", s.ik_fill},
                       {"full_ik", s.full_ik},
                       {"targets", s.targets},
                       {"one_effector", s.one_effector},
                       {"ik_fill_one", s.ik_fill_one},
                       {"full_ik_one", s.full_ik_one},
                       {"full_ik_kept", s.full_ik_kept},
                       {"displacement_weight", s.displacement_weight},
                       {"limit_weight", s.limit_weight}});
  j["samples"] = samples;
  j["total"] = {{"start", r.total.start},
                {"ik", r.total.ik},
                {"ik_fill", r.total.ik_fill},
                {"full_ik", r.total.full_ik},
                {"remaining", r.total.remaining},
                {"ik_fill_one", r.total.ik_fill_one},
                {"full_ik_one", r.total.full_ik_one},
                {"remaining_one", r.total.remaining_one}};
  return j;
}

void print_pose_eval(const PoseEvalCommandOptions& o, const PoseEvalResult& r) {
  std::printf("%s with %s: %d effectors; device IK over %d joints, full IK over %d bones; fill: %s\n",
              o.rig.c_str(), o.plan.c_str(), r.effectors, r.device_joints, r.free_bones, r.method.c_str());
  std::printf("leave-one-out position error (RMS joint distance / bind diagonal, %%)\n");
  std::printf("%-28s %8s %7s %9s %9s %9s %9s %9s %9s\n", "sample", "time s", "targets", "start", "ik",
              "ik_fill", "full_ik", "fill_one", "full_one");
  for (const PoseEvalSample& s : r.samples)
    std::printf("%-28.28s %8.3f %7d %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n", s.clip_name.c_str(), s.time,
                s.targets, 100 * s.start, 100 * s.ik, 100 * s.ik_fill, 100 * s.full_ik, 100 * s.ik_fill_one,
                100 * s.full_ik_one);
  std::printf("%-28s %8s %7s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n", "total (RMS)", "", "",
              100 * r.total.start, 100 * r.total.ik, 100 * r.total.ik_fill, 100 * r.total.full_ik,
              100 * r.total.ik_fill_one, 100 * r.total.full_ik_one);
  std::printf("remaining (ik_fill / start): %.1f%%; one effector per sample: %.1f%%\n",
              100 * r.total.remaining, 100 * r.total.remaining_one);
  std::printf(
      "solver chosen from all samples: displacement weight %g, limit weight %g, %d example starts "
      "(leave-one-out %.4f%%, %.2f CPU s)\n",
      r.choice.options.displacement_weight, r.choice.options.limit_weight, r.choice.options.example_starts,
      100 * r.choice.loo_error, r.choice_seconds);
}

int run_pose_eval(const PoseEvalCommandOptions& o) {
  Result<RigAndPlan> loaded = load_rig_and_plan(o.rig, o.plan, o.poses, "pose-eval");
  if (!loaded) {
    std::fprintf(stderr, "tangible: error: %s\n", loaded.error().c_str());
    return 1;
  }
  const Rig* rig = &loaded->rig;
  const Plan* plan = &loaded->plan;
  Result<PoseEvalResult> r = evaluate_puppet_posing(*rig, *plan);
  if (!r) {
    std::fprintf(stderr, "tangible: error: %s: %s\n", o.plan.c_str(), r.error().c_str());
    return 1;
  }
  if (o.json)
    std::printf("%s\n", pose_eval_json(o, *r).dump(1).c_str());
  else
    print_pose_eval(o, *r);
  return 0;
}

const RegisterCommand register_pose_eval{
    {"pose-eval",
     "Posing task, automated: leave-one-out device IK (with and without the pose-space fill) vs a full IK",
     [](CLI::App& cmd) -> Runner {
       auto opts = std::make_shared<PoseEvalCommandOptions>();
       cmd.add_option("rig", opts->rig, "Character (.glb or .gltf) the plan was made for")->required();
       cmd.add_option("plan", opts->plan, "Device plan (.json) from `tangible reduce`")->required();
       cmd.add_option("--poses", opts->poses, kPosesOptionHelp);
       cmd.add_flag("--json", opts->json, "Print JSON (samples, total) instead of a table");
       return [opts] { return run_pose_eval(*opts); };
     }}};

}  // namespace
}  // namespace tangible::app
