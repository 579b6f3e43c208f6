// `tangible interp-eval RIG PLAN [--method NAME]... [--json] [--poses-out FILE] [--attach]`: leave-one-out
// measurement of pose-space interpolation (docs/pose-space.md). For every sample of the plan, each method
// is built from the other samples and fed the device pose the plan fitted for it; the full pose is
// compared with the true sample by the plan's position error (RMS joint distance over deforming joints /
// bind diagonal). "rigid" (no interpolation) and the default ("auto", chosen without the held-out sample)
// are always measured.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/rig_with_poses.h"
#include "app/rig_and_plan.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_evaluation.h"

namespace tangible::app {
namespace {

struct InterpEvalOptions {
  std::string rig, plan, poses_out, poses;
  std::vector<std::string> methods;
  bool json = false;
  bool attach = false;
};

nlohmann::json by_method(const std::vector<std::string>& methods, const std::vector<double>& v) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t m = 0; m < methods.size(); ++m) j[methods[m]] = v[m];
  return j;
}

// The configuration "auto" chose without each sample (only the methods that choose).
nlohmann::json chosen_json(const std::vector<std::string>& methods, const std::vector<std::string>& chosen) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t m = 0; m < methods.size() && m < chosen.size(); ++m)
    if (!chosen[m].empty()) j[methods[m]] = chosen[m];
  return j;
}

nlohmann::json report_json(const InterpEvalOptions& o, const PoseSpaceEvalReport& r) {
  nlohmann::json j;
  j["rig"] = o.rig;
  j["plan"] = o.plan;
  j["metric"] = "RMS joint-position error over deforming joints / bind diagonal";
  j["satellites"] = o.attach ? "attached" : "sample placement";
  j["methods"] = r.methods;
  j["default_method"] = std::string(default_pose_interpolator());
  j["controlled_joints"] = r.controlled;
  j["filled_deforming_joints"] = r.filled_deforming;
  j["total"] = by_method(r.methods, r.total);
  j["total_filled"] = by_method(r.methods, r.total_filled);
  j["rigid_vs_plan_max_difference"] = r.rigid_vs_plan;
  if (!r.chosen.empty())
    j["auto_from_all_samples"] = {{"configuration", r.chosen},
                                  {"loo_error", r.chosen_loo_error},
                                  {"sample_residual_rad", r.chosen_residual}};
  nlohmann::json samples = nlohmann::json::array();
  for (const PoseSpaceEvalSample& s : r.samples)
    samples.push_back({{"plan_sample", s.plan_sample},
                       {"clip", s.clip_name},
                       {"time", s.time},
                       {"plan_position_error", s.plan_position_error},
                       {"error", by_method(r.methods, s.error)},
                       {"error_filled", by_method(r.methods, s.error_filled)},
                       {"chosen", chosen_json(r.methods, s.chosen)}});
  j["samples"] = samples;
  return j;
}

nlohmann::json poses_json(const InterpEvalOptions& o, const Rig& rig, const PoseSpaceEvalReport& r) {
  const Skeleton& sk = rig.skeleton;
  nlohmann::json j;
  j["rig"] = o.rig;
  j["plan"] = o.plan;
  j["note"] =
      "local rotation (x, y, z, w) of every joint by glTF node index, per left-out sample and method; roots "
      "carry the sample's own rotation (their placement comes from the sample), every joint keeps the "
      "sample's "
      "translation and scale";
  j["methods"] = r.methods;
  nlohmann::json samples = nlohmann::json::array();
  for (const PoseSpaceEvalSample& s : r.samples) {
    nlohmann::json poses = nlohmann::json::object();
    for (size_t m = 0; m < r.methods.size(); ++m) {
      nlohmann::json joints = nlohmann::json::array();
      for (int i = 0; i < sk.joint_count(); ++i) {
        const Eigen::Quaterniond& q = s.rotations[m][i];
        joints.push_back(
            {{"node", sk.gltf_nodes[i]}, {"name", sk.names[i]}, {"rotation", {q.x(), q.y(), q.z(), q.w()}}});
      }
      poses[r.methods[m]] = {{"error", s.error[m]}, {"joints", joints}};
    }
    samples.push_back(
        {{"plan_sample", s.plan_sample}, {"clip", s.clip_name}, {"time", s.time}, {"poses", poses}});
  }
  j["samples"] = samples;
  return j;
}

void print_text(const InterpEvalOptions& o, const PoseSpaceEvalReport& r) {
  std::printf("%s with %s: %d controlled joints, %d deforming joints filled by interpolation\n",
              o.rig.c_str(), o.plan.c_str(), r.controlled, r.filled_deforming);
  std::printf("leave-one-out position error (RMS joint distance / bind diagonal, %%)\n");
  std::printf("%-28s %8s %9s", "sample", "time s", "plan");
  for (const std::string& m : r.methods) std::printf(" %22s", m.c_str());
  std::printf("\n");
  for (const PoseSpaceEvalSample& s : r.samples) {
    std::printf("%-28.28s %8.3f %9.4f", s.clip_name.c_str(), s.time, 100 * s.plan_position_error);
    for (double e : s.error) std::printf(" %22.4f", 100 * e);
    std::printf("\n");
  }
  std::printf("%-28s %8s %9s", "total (RMS)", "", "");
  for (double e : r.total) std::printf(" %22.4f", 100 * e);
  std::printf("\n%-28s %8s %9s", "total, filled joints only", "", "");
  for (double e : r.total_filled) std::printf(" %22.4f", 100 * e);
  std::printf("\n(filled joints: the %d deforming joints with no driven joint below them)",
              r.filled_deforming);
  std::printf("\nrigid vs the plan's own error: max difference %.2g; default method: %s\n", r.rigid_vs_plan,
              std::string(default_pose_interpolator()).c_str());
  if (!r.chosen.empty())
    std::printf(
        "auto, chosen from all samples: %s (its leave-one-out error %.4f %%, residual at the samples "
        "%.2g rad); above, auto chose without each held-out sample\n",
        r.chosen.c_str(), 100 * r.chosen_loo_error, r.chosen_residual);
}

int run(const InterpEvalOptions& o) {
  Result<RigAndPlan> loaded = load_rig_and_plan(o.rig, o.plan, o.poses, "interp-eval");
  if (!loaded) {
    std::fprintf(stderr, "tangible: error: %s\n", loaded.error().c_str());
    return 1;
  }
  const Rig* rig = &loaded->rig;
  const Plan* plan = &loaded->plan;
  PoseSpaceEvalOptions eval;
  eval.attach_satellites = o.attach;
  if (!o.methods.empty()) {
    // rigid (the baseline) and the default are always measured: default_method names a key of total.
    const std::string fallback(default_pose_interpolator());
    eval.methods = {"rigid"};
    if (std::find(o.methods.begin(), o.methods.end(), fallback) == o.methods.end())
      eval.methods.push_back(fallback);
    for (const std::string& m : o.methods)
      if (m != "rigid") eval.methods.push_back(m);
  }
  Result<PoseSpaceEvalReport> report = evaluate_pose_space(*plan, *rig, eval);
  if (!report) {
    std::fprintf(stderr, "tangible: error: %s: %s\n", o.plan.c_str(), report.error().c_str());
    return 1;
  }
  if (!o.poses_out.empty()) {
    std::ofstream out(o.poses_out);
    out << poses_json(o, *rig, *report).dump(1) << "\n";
    if (!out) {
      std::fprintf(stderr, "tangible: error: %s: cannot write\n", o.poses_out.c_str());
      return 1;
    }
  }
  if (o.json)
    std::printf("%s\n", report_json(o, *report).dump(1).c_str());
  else
    print_text(o, *report);
  return 0;
}

const RegisterCommand register_interp_eval{
    {"interp-eval", "Leave-one-out error of pose-space interpolation (rigid, paper, alternatives) on a plan",
     [](CLI::App& cmd) -> Runner {
       auto opts = std::make_shared<InterpEvalOptions>();
       cmd.add_option("rig", opts->rig, "Character (.glb or .gltf) the plan was made for")->required();
       cmd.add_option("plan", opts->plan, "Device plan (.json) from `tangible reduce`")->required();
       cmd.add_option("--poses", opts->poses, kPosesOptionHelp);
       std::string names;
       for (const std::string& m : pose_interpolator_methods()) names += (names.empty() ? "" : ", ") + m;
       cmd.add_option("--method", opts->methods,
                      "Method(s) to measure besides rigid and auto, METHOD[:sample|refit[:all|leaves]] (or "
                      "auto:seen) with METHOD one of " +
                          names + " (default: the paper's delaunay:sample:all and the alternatives)");
       cmd.add_flag("--json", opts->json, "Print JSON instead of a table");
       cmd.add_option("--poses-out", opts->poses_out,
                      "Write the produced poses (per sample and method) as JSON");
       cmd.add_flag("--attach", opts->attach,
                    "Satellite roots follow their anchor joints (live mode) instead of "
                    "taking the sample's placement");
       return [opts] { return run(*opts); };
     }}};

}  // namespace
}  // namespace tangible::app
