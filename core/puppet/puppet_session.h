// PuppetSession: the reduced rig as a mouse puppet (issue 14), without any window: the pose being edited,
// its edits (rotate a driven bone, reach with an effector, pin effectors, place the root), undo/redo, and
// the pose as a recorder key. app/gui/puppet_panel.cpp draws it; tests drive it directly.
//
// The pose: driven bones (the device's joints) are the puppet's unknowns; every other bone is filled by the
// pose-space interpolator from them after every change (as in live mode, LivePose); the roots take the
// root placement: root local = placement * filled root rotation, translation placement * bind translation
// (the frame above the roots, Skeleton::root_parent_world). Pins hold their world position through every
// edit: after an edit the chains of the pinned effectors are re-solved on the filled pose (PuppetIk).
// Issue 27: a reach (and the pins' re-solve) is the puppet solver's two stages (PuppetIk): in the pose
// space (driven bones, the fill inside), then every bone above the edit's targets as residual freedom
// with the fill held, with the full-IK guard; soft joint limits from the samples (puppet_limits.h); the
// settings chosen for this character at create() by leave-one-out on its samples (puppet_choice.h).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/device/retarget.h"
#include "core/live/recorder.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/puppet/puppet_choice.h"
#include "core/puppet/puppet_effectors.h"
#include "core/puppet/puppet_ik.h"
#include "core/rig/rig.h"

namespace tangible {

struct PuppetPin {
  int effector = -1;                                   // index into effectors()
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world point it holds
};

// Everything an undo step restores.
struct PuppetSnapshot {
  Pose pose;
  Trs placement;
  std::vector<PuppetPin> pins;
};

struct PuppetOptions {
  // Per edit (a drag calls reach() once a frame, warm-started). The example starts (the pose space's keys)
  // are tried only when a reach ends more than 5% of the bind diagonal off its target: a drag that fails
  // visibly, not one a frame or two behind the mouse (whose next frames keep descending, and which must
  // stay well under a millisecond: bench_puppet).
  // The residual stage runs when the pose space leaves a target more than 0.1% of the bind diagonal off
  // (what the pose space reaches, e.g. a pin it holds, is not bent further).
  // The guard's full IK runs when a reach ends more than 1% of the bind diagonal off (an unreachable
  // target, or a frame the solve has not caught up in). create() sets displacement_weight, limit_weight
  // and example_starts to the character's choice (solver_choice()).
  IkOptions ik{.example_threshold = 0.05, .residual_threshold = 1e-3, .guard_threshold = 0.01};
  double pin_weight = 100.0;   // pins' weight relative to the dragged effector
  size_t history_limit = 200;  // undo steps kept
};

class PuppetSession {
 public:
  // Inputs:  rig (outlives the session), plan made for it, method: pose interpolator name ("" = default);
  //          interpolator: optional ready-built interpolator over pose_space_samples(plan) (then `method`
  //          is ignored); choose: make the per-character choice of the solver's settings (puppet_choice.h,
  //          < 2 s on the corpus rigs); false keeps PuppetOptions' (tests, tools that set their own).
  // Errors:  make_retarget's, pose_space_samples', an unknown method, the interpolator's build errors,
  //          a plan without joint parts.
  static Result<PuppetSession> create(const Rig& rig, const Plan& plan, std::string_view method = "",
                                      std::shared_ptr<PoseInterpolator> interpolator = nullptr,
                                      bool choose = true);

  const Pose& pose() const { return pose_; }              // #J local transforms, filled
  const Matrix4dVector& world() const { return world_; }  // #J world matrices of pose()
  const std::vector<PuppetEffector>& effectors() const { return effectors_; }
  const Retarget& retarget() const { return retarget_; }
  const Trs& placement() const { return placement_; }
  const std::vector<PuppetPin>& pins() const { return pins_; }
  double diagonal() const { return diagonal_; }
  std::string_view method() const { return interpolator_->name(); }
  // The fill for people: for "auto" the configuration chosen and its leave-one-out error.
  std::string fill_description() const { return describe_pose_interpolator(*interpolator_); }
  // The same in plain words, and the method for a tooltip (pose_interpolator_factory.h).
  FillWords fill_words() const {
    return plain_fill_words(interpolator_.get(),
                            retarget_.joint_count - static_cast<int>(retarget_.bones.size()));
  }
  Eigen::Vector3d joint_position(int joint) const { return world_[joint].block<3, 1>(0, 3); }
  Eigen::Vector3d effector_position(int e) const { return joint_position(effectors_[e].joint); }
  PuppetOptions options;

  // Rotate: turns driven bone d (Retarget::bones index) about its joint by `world_rotation` (a rotation
  // in world axes), then holds the pins (the turned bone stays as set).
  void rotate_driven(int d, const Eigen::Quaterniond& world_rotation);
  // Reach: moves effector e toward the world point `target`: its chain and the pinned chains are solved
  // (warm start from the current pose, regularised toward it). One call per frame of a drag.
  IkResult reach(int e, const Eigen::Vector3d& target);
  // Root placement (frame above the roots): translation and rotation of the whole character; pins hold.
  void set_placement(const Trs& placement);
  // Pins effector e where it is now (or unpins it).
  void set_pinned(int e, bool pinned);
  bool pinned(int e) const;
  // Re-solves the pinned chains so every pin holds (after outside changes); returns the solve's result.
  IkResult hold_pins(int keep_driven = -1);
  // The joint limits (from the samples; empty when they could not be made) and, per effector, whether a
  // bone that moves it (any bone above it) stands at or beyond its limit now (by more than 1e-3 rad):
  // what a handle shows.
  const PuppetJointLimits& joint_limits() const { return ik_->limits(); }
  bool limit_reached(int e) const;
  // The settings chosen at create() (measured false: not chosen, PuppetOptions' kept).
  const PuppetSolverChoice& solver_choice() const { return choice_; }
  // Largest pin error now, as a fraction of the bind diagonal (0 without pins).
  double pin_error() const;

  // Shows a recorded pose (a key: #J local rotations, #roots root translations) as it is (not re-filled)
  // and continues from it: the placement is recovered from the first root; the next edit fills again.
  void set_key_pose(std::span<const Eigen::Quaterniond> rotations, std::span<const Eigen::Vector3d> roots);
  // The current pose as a recorder key at `time` (TakeKey: every local rotation, the roots' translations).
  TakeKey key(double time) const;
  // The bind pose (with the current placement), pins dropped.
  void reset();

  // Undo: an edit is everything between begin_edit() and end_edit() (a drag, a click). end_edit() keeps an
  // undo step when the state changed. undo()/redo() restore snapshots exactly.
  void begin_edit();
  bool end_edit();  // true when an undo step was kept
  bool undo();
  bool redo();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  PuppetSnapshot snapshot() const { return {pose_, placement_, pins_}; }
  void restore(const PuppetSnapshot& s);

 private:
  void refill();       // fills pose_ and world_ from the driven rotations and the placement
  void place_roots();  // root translations and the fill's root prefix from placement_
  void set_free_for(int reach_effector, int keep_driven);
  const Rig* rig_ = nullptr;
  Retarget retarget_;
  std::shared_ptr<PoseInterpolator> interpolator_;
  std::vector<PuppetEffector> effectors_;
  std::vector<int> roots_;
  Pose bind_;
  double diagonal_ = 1.0;
  std::optional<PuppetIk> ik_;
  Pose pose_;
  Matrix4dVector world_;
  Trs placement_;
  std::vector<PuppetPin> pins_;
  std::optional<PuppetSnapshot> edit_start_;
  std::vector<PuppetSnapshot> undo_, redo_;
  PuppetSolverChoice choice_;
  std::vector<int> free_scratch_, residual_scratch_, target_joints_;
  std::vector<IkTarget> targets_;
  std::vector<Eigen::Quaterniond> reference_;
};

}  // namespace tangible
