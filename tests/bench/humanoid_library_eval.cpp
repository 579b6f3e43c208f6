// Issue 26 measurement: on humanoids that have clips, the plan designed from the built-in pose library alone
// (clips stripped) against the plan designed from the file's own clips, both scored on the file's real clip
// sample poses. Score of a plan: fit the plan's driven bones to every real sample pose with the reduction's
// own pose fit (pose_fit.h, within the kit's end stops), then the checker's position error (RMS
// joint-position error over deforming joints / bind diagonal, pose_error.h), RMS over samples, as a ratio to
// all-rigid. Prints one row per rig, then the geometric mean and the worst of (ratio from library / ratio
// from clips). Bars (issue 26): geometric mean <= 1.5, worst <= 2.5. A rig whose clip plan is exact on its
// own clips (ratio below 1e-6: the clips move no more joints than the plan drives, e.g. RiggedFigure's one
// two-key clip moves 4 joints) has no defined quotient; it is printed ("exact") and left out of the mean and
// the worst.
//
// Usage: humanoid_library_eval [RIG.glb ...]   (default: the corpus humanoids, CesiumMan from
// corpus/bad-inputs (Draco) and assets/dancer.glb)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/humanoid/humanoid_recognition.h"
#include "core/humanoid/pose_library.h"
#include "core/reduction/joint_reach.h"
#include "core/reduction/node_weights.h"
#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"

using namespace tangible;

namespace {

struct Score {
  double device = 0.0, rigid = 0.0;
  double ratio() const { return rigid > 0 ? device / rigid : 0.0; }
};

Score score_on_samples(const Rig& rig, const Plan& plan, const ReductionOptions& ro) {
  const Skeleton& sk = rig.skeleton;
  const ErrorModel model = make_error_model(sk, node_weights(sk, rig.mesh), ro.error);
  std::vector<uint8_t> driven(sk.joint_count(), 0);
  for (const PlanPart& p : plan.parts)
    if (p.kind == PartKind::kJoint && p.joint >= 0) driven[p.joint] = 1;
  const JointReach reach = joint_reach(plan);
  PoseFitOptions fit = ro.fit;
  if (!reach.bones.empty()) fit.reach = &reach;
  const std::vector<Eigen::Quaterniond> bind = bind_rotations(sk);
  double sum = 0.0, sum_rigid = 0.0;
  for (const SamplePose& sp : rig.samples) {
    const SampleTargets targets = make_sample_targets(sk, model, sp.pose, model.attach_satellites);
    std::vector<Eigen::Quaterniond> rotations;
    fit_pose(sk, model, targets, driven, fit, &rotations);
    Matrix4dVector world_sample, world_dev;
    device_pose_world(sk, model, sp.pose, local_rotations_of(sp.pose), false, world_sample);
    device_pose_world(sk, model, sp.pose, rotations, false, world_dev);
    const double e = position_error(model, world_dev, world_sample);
    device_pose_world(sk, model, sp.pose, bind, false, world_dev);
    const double r = position_error(model, world_dev, world_sample);
    sum += e * e, sum_rigid += r * r;
  }
  const double n = static_cast<double>(std::max<size_t>(1, rig.samples.size()));
  return {std::sqrt(sum / n), std::sqrt(sum_rigid / n)};
}

std::string joint_list(const Rig& rig, const Plan& plan) {
  std::string s;
  for (const PlanPart& p : plan.parts)
    if (p.kind == PartKind::kJoint) s += (s.empty() ? "" : " ") + rig.skeleton.names[p.joint];
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = TANGIBLE_SOURCE_DIR;
  std::vector<std::string> rigs;
  for (int i = 1; i < argc; ++i) rigs.push_back(argv[i]);
  if (rigs.empty())
    rigs = {src + "/../shared/corpus/RobotExpressive/RobotExpressive.glb",
            src + "/../shared/corpus/RiggedFigure/RiggedFigure.glb",
            src + "/../shared/corpus/bad-inputs/CesiumMan_Draco/CesiumMan.gltf", src + "/assets/dancer.glb"};
  Result<Kit> kit = io::read_kit(src + "/assets/kits/default.json");
  if (!kit) {
    std::fprintf(stderr, "humanoid_library_eval: %s\n", kit.error().c_str());
    return 1;
  }
  ReductionOptions ro;
  std::printf("%-22s %8s %8s %14s %14s %10s  %s\n", "rig", "map", "samples", "ratio(clips)", "ratio(library)",
              "lib/clips", "joints (library plan | clips plan)");
  double log_sum = 0.0, worst = 0.0;
  int counted = 0;
  for (const std::string& path : rigs) {
    Result<Rig> rig = io::import_gltf(path);
    if (!rig) {
      std::fprintf(stderr, "humanoid_library_eval: %s\n", rig.error().c_str());
      return 1;
    }
    const std::string name = path.substr(path.find_last_of('/') + 1);
    std::string why;
    const HumanoidMap map =
        rig->humanoid.is_humanoid() ? rig->humanoid : recognize_humanoid(rig->skeleton, &why);
    if (!map.is_humanoid()) {
      std::printf("%-22s not a humanoid: %s\n", name.c_str(), why.c_str());
      continue;
    }
    if (rig->samples.empty()) {
      std::printf("%-22s no clips to score on\n", name.c_str());
      continue;
    }
    Rig library_rig = *rig;
    library_rig.clips.clear();
    library_rig.samples = library_sample_poses(rig->skeleton, map);
    const auto t0 = std::chrono::steady_clock::now();
    Result<Plan> from_clips = reduce(*rig, *kit, ro);
    Result<Plan> from_library = reduce(library_rig, *kit, ro);
    if (!from_clips || !from_library) {
      std::fprintf(stderr, "humanoid_library_eval: %s: %s\n", name.c_str(),
                   (!from_clips ? from_clips.error() : from_library.error()).c_str());
      return 1;
    }
    const Score clips = score_on_samples(*rig, *from_clips, ro);
    const Score library = score_on_samples(*rig, *from_library, ro);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool exact = clips.ratio() < 1e-6;
    const double q = exact ? 0.0 : library.ratio() / clips.ratio();
    if (!exact) log_sum += std::log(q), worst = std::max(worst, q), ++counted;
    char quotient[32];
    std::snprintf(quotient, sizeof quotient, exact ? "exact" : "%.3f", q);
    std::printf("%-22s %8s %8zu %14.4f %14.4f %10s  %s | %s  (%.1f s)\n", name.c_str(),
                std::string(humanoid_source_name(map.source)).c_str(), rig->samples.size(), clips.ratio(),
                library.ratio(), quotient, joint_list(*rig, *from_library).c_str(),
                joint_list(*rig, *from_clips).c_str(), seconds);
    std::fflush(stdout);
  }
  if (counted > 0)
    std::printf("geometric mean of lib/clips over %d humanoids: %.3f (bar 1.5); worst %.3f (bar 2.5)\n",
                counted, std::exp(log_sum / counted), worst);
  return 0;
}
