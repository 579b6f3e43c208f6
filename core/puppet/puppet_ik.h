// PuppetIk: inverse kinematics of world-position targets over a chosen set of free joints, with the
// pose-space fill inside the solve (issue 14: the mouse puppet and `tangible pose-eval`).
//
// Unknowns: the local rotations of the free joints, updated on the right, R_f <- R_f exp([w_f]x) (w_f in the
// joint's own rotated frame, radians). Objective (dimensionless, D = the bind diagonal):
//   E = sum_t weight_t |p_t - target_t|^2 / D^2  +  lambda sum_f g_f^T (I + kappa G_f) g_f,
//   g_f = log(R_ref_f^-1 R_f)
// where p_t is the world position of target joint t on the FILLED pose: after every step the joints the
// interpolator fills are recomputed from the controlled rotations (PoseInterpolator::query), so targets and
// pins hold on the pose the user sees. lambda regularises toward the reference pose (the pose when the drag
// began, or the start pose) so that nothing jumps.
//
// G_f (3x3, dimensionless) weighs a turn of f by how far it moves the skeleton: g^T G_f g is, for a small
// turn g of f alone with its subtree rigid, the mean over the N deforming joints of their squared
// displacement / D^2 (G_f = (1/N) sum over deforming joints i below f of |y_i|^2 I - y_i y_i^T, y_i = i's
// bind position in f's frame / D). kappa = IkOptions::displacement_weight: a joint that carries the whole
// body (hips, spine) costs more per radian than a wrist, so the solve bends the limbs toward a target
// before it tips the body (with kappa = 0 every radian costs the same, and the nullspace of an
// underdetermined reach went to the trunk: the dancer's spine 55 degrees off to raise a hand).
//
// Example starts (IkOptions::example_starts, IkFill::examples): a local minimum of E far from the answer
// (a reach that needs a large turn the fill makes, the Apatosaurus' body turned 100 degrees) is escaped by
// descending again from the pose space's sample poses that stand lowest in E, keeping the lowest E reached.
//
// Method: Levenberg-Marquardt. The Jacobian is analytic (the same first-order term as pose_fit's, derived
// in docs/reduction.md): for target t below free joint f,
//   dp_t / dw_f = -A_f [A_f^-1 (p_t - o_f)]x,   A_f = world linear map of f's frame without its scale,
// summed over every joint above t whose rotation moves with w_f: the free joints themselves and the
// joints the interpolator fills from them (chain rule: dp_t / dw_f = sum_j dp_t / dtheta_j dtheta_j / dw_f,
// dtheta_j / dw_f by forward differences through the interpolator's query, 3 #F queries each time they
// are refreshed: every IkOptions::fill_rate_refresh iterations, as they change slowly with the pose). A
// target below a filled joint (an effector past a filled wrist) so moves as the solve expects, and the
// solve converges on the filled pose instead of stalling where the fill undoes the step.
//
// Residual stage (issue 27, set_residual): the pose-space solve above moves the body the way the
// character's own animations do, but its reach is limited to what the device joints and the fill can
// make. With residual joints set, the solve continues from that filled pose with the free joints AND the
// residual joints free and the fill held (no interpolator: every residual joint's rotation is its own
// unknown), regularised toward the filled pose (same lambda, same metric): the residual freedom corrects
// what the pose space cannot reach, and stays small where it can. Full-IK guard: when the result still
// leaves a target farther than IkOptions::guard_threshold (fraction of D), the same joints (free and
// residual) are also solved from the start pose without any fill (a full IK of those bones, regularised
// toward `reference`), and the result with the smaller reach term (sum_t weight_t |p_t - target_t|^2 / D^2)
// is kept (IkResult::full_ik_kept): the fill never makes a reach worse than a full IK of the same bones.
// Give as residual joints every bone above the targets (bones not above a target cannot move one).
//
// Soft joint limits (set_limits, puppet_limits.h; IkOptions::limit_weight): E gains
// limit_weight * sum_f |excess_f|^2 over the free joints (residual stage: free and residual joints),
// excess = how far the joint's rotation lies outside its box (radians), with the Gauss-Newton term of
// the box's side (d excess / d w taken as the identity, exact at the bind rotation).
//
// Built once (allocates); solve() allocates nothing once the free set is set, except when it tries the
// example starts (a copy of the pose per start).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <vector>

#include "core/common/result.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/puppet/puppet_limits.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct IkTarget {
  int joint = -1;                                      // skeleton joint whose world origin should reach...
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // ...this world point (file units)
  double weight = 1.0;                                 // relative weight (pins use more)
};

struct IkOptions {
  int max_iterations = 30;           // accepted or rejected steps
  double regularization = 1e-4;      // lambda above (per rad^2, in units of D^2)
  double stop_error = 1e-5;          // stop when every target is within this fraction of D...
  double relative_tolerance = 1e-9;  // ...or when E decreases by less than this fraction
  int fill_rate_refresh = 8;  // the fill's rates are recomputed every this many iterations (1 = always)
  // kappa above (0: every radian of every free joint costs the same). 150 was chosen on pose-eval over the
  // 13 demo and corpus rigs: mean remaining 18.7% at 150, 19.0% at 50, 19.6% at 0 (example starts tried
  // after every descent); 19.1% at 150 with the 1% threshold below. Not tuned per rig.
  double displacement_weight = 150.0;
  // Example starts (IkFill::examples): when the descent from the given pose ends (stopped or capped) with
  // some target still farther than example_threshold (fraction of D; 0 = always), the descent is repeated
  // from the example_starts examples with the lowest E where they stand, and the lowest E of all is
  // returned. A reach within the threshold costs nothing more; one beyond it the screening of every
  // example (a fill each) and up to example_starts more descents. PuppetSession raises the threshold for
  // its per-frame drags (PuppetOptions).
  int example_starts = 4;
  double example_threshold = 0.01;
  // Soft joint limits' weight (per rad^2 outside the box, in units of D^2; 0 = off; needs set_limits).
  double limit_weight = 0.0;
  // The residual stage runs when the pose-space stage leaves a target farther than this (fraction of D;
  // with residual joints set): what the pose space reached is not corrected.
  double residual_threshold = 0.0;
  // The full-IK guard (residual stage only): run when the result leaves a target farther than this
  // (fraction of D); negative = never.
  double guard_threshold = 0.0;
  // IkResult::reached: every target within this fraction of D.
  double reach_tolerance = 0.01;
};

struct IkResult {
  double objective_start = 0.0;  // E at the start
  double objective = 0.0;        // E at the end
  double max_error = 0.0;        // largest |p_t - target_t| / D at the end
  int iterations = 0;
  bool converged = false;  // stopped by stop_error or the tolerance, not the cap
  double reach = 0.0;      // sum_t weight_t |p_t - target_t|^2 / D^2 at the end (E without regularisation)
  bool reached = false;    // max_error <= IkOptions::reach_tolerance
  // Not reached, and the last descent stopped at a minimum (no descent left, or the tolerance): the
  // targets are out of reach and the pose is the nearest reachable one the solve found (for one target:
  // the nearest reachable point, up to the small regularisation).
  bool unreachable = false;
  bool full_ik_kept = false;  // the full-IK guard's result was kept (residual stage)
  bool limited = false;  // a free or residual joint ended outside its box by > 1e-3 rad (with limits set)
};

// How the joints that are not free get their rotations.
struct IkFill {
  const PoseInterpolator* interpolator = nullptr;  // nullptr: they keep the rotations the pose has
  std::vector<int> controlled;                     // #C the interpolator's controlled joints (its order)
  // true: roots keep the pose's local transform (placed from outside); false: a root's rotation is
  // root_prefix[k] * filled rotation, as live mode composes the root placement (LivePose).
  bool keep_roots = true;
  std::vector<Eigen::Quaterniond> root_prefix;  // Skeleton::roots() order (used when keep_roots is false)
  // Optional example poses of the controlled joints (#K x #C, `controlled` order): the pose space's sample
  // keys. A solve may also start from them (IkOptions::example_starts): the free joints take the example's
  // rotations, the other joints keep the pose's.
  std::vector<std::vector<Eigen::Quaterniond>> examples;
};

class PuppetIk {
 public:
  // Errors: a free joint out of range, repeated, or (with an interpolator) not among its controlled joints;
  // a controlled joint out of range; an example without one rotation per controlled joint; a non-positive
  // diagonal.
  static Result<PuppetIk> create(const Skeleton& skeleton, double diagonal, IkFill fill);

  // Chooses the unknowns (#F distinct skeleton joints). Same errors as create. Allocates.
  Status set_free(std::span<const int> free_joints);
  const std::vector<int>& free_joints() const { return free_; }
  // The residual joints (see above; #R distinct joints, may overlap the free ones; empty = no residual
  // stage). Errors: a joint out of range or a root. Allocates.
  Status set_residual(std::span<const int> residual_joints);
  const std::vector<int>& residual_joints() const { return residual_set_; }
  // Soft joint limits (IkOptions::limit_weight); empty = none. Errors: sizes that are not #J.
  Status set_limits(PuppetJointLimits limits);
  const PuppetJointLimits& limits() const { return limits_; }
  // Sets every root's prefix rotation (IkFill::root_prefix; used when keep_roots is false).
  void set_root_prefix(const Eigen::Quaterniond& q) { fill_.root_prefix.assign(roots_.size(), q); }

  // Recomputes the filled joints of `pose` from its controlled rotations (no-op without an interpolator)
  // and its world matrices (world()).
  void fill(Pose& pose);
  // Inputs:  pose       #J local transforms: start of the solve; on return the solved, filled pose
  //          reference  #J local rotations the regularisation pulls toward (only free joints read)
  //          targets    world-position targets (joints in range)
  // world() holds the returned pose's world matrices.
  IkResult solve(Pose& pose, std::span<const Eigen::Quaterniond> reference, std::span<const IkTarget> targets,
                 const IkOptions& options = {});

  const Matrix4dVector& world() const { return world_; }
  double diagonal() const { return diagonal_; }
  const Skeleton& skeleton() const { return *skeleton_; }

 private:
  // joint_rates_ at `pose` (filled): d(local rotation of joint j) / d(unknowns), the free joints' own
  // identity blocks plus, with an interpolator, what the fill does with them.
  void joint_rates(const Pose& pose);
  // One Levenberg-Marquardt descent from `pose` (solve() without the example starts).
  IkResult descend(Pose& pose, std::span<const Eigen::Quaterniond> reference,
                   std::span<const IkTarget> targets, const IkOptions& options);
  // E = target_objective + lambda * regularisation of `pose` (filled, world() current).
  double regularisation(const Pose& pose, std::span<const Eigen::Quaterniond> reference, double lambda) const;
  // sum_t weight_t |p_t - target_t|^2 / D^2 on world(); *max_error = max |p_t - target_t| / D.
  double target_objective(std::span<const IkTarget> targets, double* max_error) const;
  // E's limit term of the free joints of `pose`.
  double limit_term(const Pose& pose, double weight) const;
  // The fill-stage solve (descend and the example starts).
  IkResult solve_filled(Pose& pose, std::span<const Eigen::Quaterniond> reference,
                        std::span<const IkTarget> targets, const IkOptions& options);
  const Skeleton* skeleton_ = nullptr;  // outlives the solver
  double diagonal_ = 1.0;
  IkFill fill_;
  std::vector<int> roots_;
  std::vector<int> free_;
  std::vector<int> residual_set_;
  PuppetJointLimits limits_;
  // The residual stage's solver (no fill; free = free_ and residual_), made by set_residual.
  std::shared_ptr<PuppetIk> residual_ik_;
  // scratch
  Matrix4dVector world_;
  std::vector<Eigen::Quaterniond> controlled_, filled_;
  std::vector<Eigen::Quaterniond> perturbed_controlled_, perturbed_filled_;  // the fill's differences
  std::vector<int> free_slot_;                 // #J: index among fill_.controlled of a free joint, else -1
  std::vector<uint8_t> controlled_flag_;       // #J: 1 for the interpolator's controlled joints
  std::vector<Eigen::Matrix3d> joint_metric_;  // #J: G_j above (bind pose)
  std::vector<Eigen::Matrix3d> metric_;        // #F: I + kappa G_f of the free joints (set by solve)
  Eigen::MatrixXd joint_rates_;  // 3#J x 3#F: rotation-vector rate of every joint's local rotation
  Pose trial_, example_pose_, best_pose_, start_pose_, guard_pose_;
  std::vector<Eigen::Quaterniond> stage_reference_;
  std::vector<int> stage_free_;
  std::vector<std::pair<double, int>> example_order_;
  std::vector<int> free_controlled_;     // #F: index among fill_.controlled of each free joint (-1 if none)
  std::vector<int> free_index_;          // #J: index among free_ of a free joint, else -1
  std::vector<Eigen::Matrix3d> blocks_;  // #F: the regularisation's and limits' 3x3 blocks (Woodbury solve)
  Eigen::MatrixXd jd_, small_;
  Eigen::VectorXd small_rhs_;
  Eigen::MatrixXd jacobian_, normal_;
  Eigen::VectorXd residual_, gradient_, step_;
};

}  // namespace tangible
