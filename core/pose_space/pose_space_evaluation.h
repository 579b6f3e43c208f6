// pose_space_evaluation: leave-one-out measurement of pose interpolators on a plan's sample poses
// (`tangible interp-eval`). For each sample s, every method is built from the other samples and queried
// with the device pose the plan fitted for s; the full pose it produces is compared with the true
// sample s by the plan's position error (pose_error.h: RMS joint-position distance over deforming
// joints / bind diagonal, with the sample's own translations, scales and root placement).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/reduction/pose_error.h"
#include "core/rig/rig.h"

namespace tangible {

// One measured configuration: an interpolator and the sample data it is built from. Written
// "METHOD[:sample|refit[:all|leaves]]", e.g. "delaunay:sample:all" (the paper) or "rbf" (= rbf:refit:leaves,
// the defaults of PoseSpaceSampleOptions).
struct PoseSpaceEvalMethod {
  std::string label;         // as written
  std::string interpolator;  // make_pose_interpolator name
  PoseSpaceSampleOptions data;
  bool seen = false;  // "auto:seen"
};
// Errors: an unknown method, value source or fill set (naming it).
Result<PoseSpaceEvalMethod> parse_eval_method(const std::string& text);
// rigid, the paper (delaunay:sample:all) and the alternatives (docs/pose-space.md).
std::vector<std::string> default_eval_methods();

struct PoseSpaceEvalOptions {
  std::vector<std::string> methods = default_eval_methods();  // parse_eval_method texts
  // Satellite roots follow their anchor (live mode) instead of taking the sample's placement (the
  // plan's position error); pose_error.h.
  bool attach_satellites = false;
};

struct PoseSpaceEvalSample {
  int plan_sample = -1;  // index into Plan::samples
  std::string clip_name;
  double time = 0.0;                 // seconds
  double plan_position_error = 0.0;  // as stored in the plan
  std::vector<double> error;         // #M position error of each method (all deforming joints)
  std::vector<double> error_filled;  // #M the same over the deforming joints interpolation fills
  std::vector<std::string> chosen;   // #M the configuration "auto" chose without this sample ("" for others)
  std::vector<std::vector<Eigen::Quaterniond>> rotations;  // #M x #J produced local rotations (roots: the
                                                           // sample's, as the error places them)
};

struct PoseSpaceEvalReport {
  std::vector<std::string> methods;          // #M
  std::vector<PoseSpaceEvalSample> samples;  // #S
  std::vector<double> total;                 // #M RMS over samples of error
  std::vector<double> total_filled;          // #M RMS over samples of error_filled
  int controlled = 0;                        // joints the device drives
  int filled_deforming = 0;                  // deforming joints interpolation fills (no driven joint below)
  // Largest |rigid error - plan's position_error| over samples (0 when "rigid" is not among the methods):
  // shows that the evaluation measures what the reduction measured.
  double rigid_vs_plan = 0.0;
  // With "auto" among the methods: the choice from all samples (what the window and `record` use), its
  // leave-one-out error as the choice measured it, and its residual at the samples (radians).
  std::string chosen;
  double chosen_loo_error = 0.0;
  double chosen_residual = 0.0;
};

// Errors: an unknown method, a plan that does not fit the rig (pose_space_samples.h), fewer than 2
// samples, a method that fails to build (naming the method and the left-out sample).
Result<PoseSpaceEvalReport> evaluate_pose_space(const Plan& plan, const Rig& rig,
                                                const PoseSpaceEvalOptions& options = {});

}  // namespace tangible
