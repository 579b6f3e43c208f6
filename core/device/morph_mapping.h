// morph_mapping: joint angles -> blend-shape (morph-target) weights (issue 18; paper §5, Fig. 15: "a V shape
// for smiling, a ^ for frowning, and twist opens the mouth").
//
// Sections:
//   1. Data: MorphSource (what gives four angles), MorphAngle, MorphMappingRow, MorphMapping.
//   2. Checking and evaluating a mapping (the per-frame call).
//   3. Proposals: the paper's default, and a least-squares fit over the sample poses of the clips that
//      animate weights.
//
// The mapping is a short table that the window edits and the project file stores (io/ serialises it), one
// row per (source, angle, channel):
//
//   source      angle    channel        angle for weight 0   angle for weight 1
//   J2          bend a   smile          0 deg                 45 deg
//   J2          bend a   frown          0 deg                -45 deg
//
// A row contributes (angle - angle_zero) / (angle_one - angle_zero) to its channel's weight. It is linear on
// both sides (below angle_zero it is negative), so the rows of one channel add up (and may cancel); the
// channel's sum is then clamped to [0, 1]. A channel no row names keeps the weight it came in with (the
// character's default weight, or a clip's). Angles are radians in the data; the table shows degrees.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/common/result.h"
#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/rig/rig.h"

namespace tangible {

// ---- 1. Data ---------------------------------------------------------------------------------------------

enum class MorphSourceKind : uint8_t {
  kFreeJoint,  // a joint part plugged beside the plan's tree (no bone): index = its rank among the free joint
               // parts, in increasing part id (0 = the free part with the smallest id)
  kPlanJoint,  // a joint part of the plan doing double duty: index into Plan::parts (a joint part); its
               // calibrated angles, from the device or the virtual device's sliders
  kSlider,     // a virtual slider set of four angles in the window, not tied to the plan: index = its number
  kPoseJoint,  // a skeleton joint of the pose on screen (the mouse puppet's, a clip's): index = joint; its
               // angles are those of its local rotation relative to bind (morph_fit_joint_of_skeleton)
};

// Something that gives four joint angles (JointAngles, radians) every frame. The app reads them; the
// mapping only says which.
struct MorphSource {
  MorphSourceKind kind = MorphSourceKind::kFreeJoint;
  int index = 0;  // meaning per kind (above), >= 0
  bool operator==(const MorphSource&) const = default;
};

// Which angle of a source a row reads. kTwist is the whole twist, twist1 + twist2: a joint's rotation fixes
// only the sum when the bends are small (joint_angles.h), and the fit reads poses, so it maps the sum.
enum class MorphAngle : uint8_t { kTwist1, kBendA, kBendB, kTwist2, kTwist };

struct MorphMappingRow {
  int source = 0;   // into MorphMapping::sources
  MorphAngle angle = MorphAngle::kBendA;
  int channel = 0;  // morph channel of the rig (morph_targets.h: all groups' targets in order), [0, #M)
  double angle_zero = 0.0;  // radians: the angle at which this row contributes weight 0
  double angle_one = 0.0;   // radians: the angle at which it contributes weight 1; != angle_zero
  bool operator==(const MorphMappingRow&) const = default;
};

struct MorphMapping {
  std::vector<MorphSource> sources;  // #S
  std::vector<MorphMappingRow> rows;  // any order; a channel may have several rows (they add up)
  bool operator==(const MorphMapping&) const = default;
};

// Names for the table and the project file: "free joint", "plan joint", "slider", "pose joint"; "twist 1",
// "bend a", "bend b", "twist 2", "twist". The parsers return false on an unknown name.
const char* morph_source_kind_name(MorphSourceKind kind);
const char* morph_angle_name(MorphAngle angle);
bool parse_morph_source_kind(const std::string& name, MorphSourceKind& kind);
bool parse_morph_angle(const std::string& name, MorphAngle& angle);

// The value of `angle` in `a` (radians; kTwist = twist1 + twist2).
double morph_angle_value(const JointAngles& a, MorphAngle angle);

// ---- 2. Checking and evaluating ---------------------------------------------------------------------------

// The rules every mapping obeys: sources have an index >= 0 (with a plan: a kPlanJoint names one of its
// joint parts); rows name a source of the mapping, a known angle, a channel in [0, channel_count), finite
// angles and angle_one - angle_zero of at least 1e-6 rad. Messages name the element, e.g.
// "morph mapping: rows[3].channel: 7 is not a morph channel (the character has 4)".
Status check_morph_mapping(const MorphMapping& mapping, int channel_count, const Plan* plan = nullptr);

// Inputs:  mapping        checked against #M = weights.size() (the checks are redone, without allocating)
//          source_angles  #S angles, one per mapping source in its order (radians, calibrated model angles)
// In/out:  weights        #M morph weights in channel order: on input the weights of undriven channels
//                         (defaults or a clip's); channels some row names are overwritten with the clamped
//                         sum of their rows, in [0, 1]
// Errors (weights untouched): a size mismatch, or the first row check_morph_mapping would refuse.
Status evaluate_morph_mapping(const MorphMapping& mapping, std::span<const JointAngles> source_angles,
                              std::span<float> weights);

// ---- 3. Proposals -----------------------------------------------------------------------------------------

// The paper's layout on one source, for a character whose clips animate no weights: bend a positive ->
// channel 0 (a V: smile), bend a negative -> channel 1 (a ^: frown), twist -> channel 2 (mouth open), bend b
// -> channel 3; full weight at 45 degrees. Channels beyond the fourth are not driven; with fewer than four
// channels only the existing ones get their row.
MorphMapping default_morph_mapping(int channel_count, const MorphSource& source = {});

// How a sample's rotation R of the proposal's source is read off a pose:
//   R = pre^-1 * q_local(joint) * post^-1  (unit quaternions; q_local in the joint's parent frame),
// then angles = joint_angles_from_rotation(R) (twist split evenly, bends within +-90 degrees).
struct MorphFitJoint {
  int joint = -1;  // skeleton joint
  Eigen::Quaterniond pre = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond post = Eigen::Quaterniond::Identity();
};
// The joint's rotation relative to its bind rotation, in its bind frame: pre = bind rotation, post = 1.
MorphFitJoint morph_fit_joint_of_skeleton(const Skeleton& skeleton, int joint);
// What the plan's joint part `part` reads (plan.h: q_bone = pre * R * post), on the bone it drives.
// Errors: part out of range or not a joint part.
Result<MorphFitJoint> morph_fit_joint_of_plan(const Plan& plan, int part);

struct MorphFitOptions {
  // An angle whose term changes a channel's weight by less than this over the samples' range of that angle
  // is left out and the channel refitted without it (keeps the table short; weight units).
  double term_threshold = 0.05;
  // A channel whose sample weights vary by less than this is left undriven (its default weight stays).
  double flat_channel = 1e-4;
  int max_iterations = 50;  // of the clamped fit (below)
};

struct MorphFit {
  MorphMapping mapping;  // one source (the one asked for), rows in channel order
  bool fitted = false;   // false: no clip animates weights, the mapping is default_morph_mapping
  int sample_count = 0;  // #N sample poses fitted
  // Over the samples, evaluate_morph_mapping's weights (base: the channels' default weights) minus the
  // sample's: RMS per channel (#M), RMS over all samples and channels, largest absolute difference.
  std::vector<double> channel_rms;
  double rms = 0.0;
  double max_error = 0.0;
};

// The fit itself, on any angles and weights:
// Inputs:  angles   #N angles of the source at each sample (radians)
//          weights  #N x #M weights at each sample (channel order)
//          base     #M weights of undriven channels (the default weights)
//          source   the mapping's one source
// Per channel, weight ~ clamp(c + g_t * twist + g_a * bend_a + g_b * bend_b, 0, 1) over the three angles a
// pose determines (MorphAngle: twist1 + twist2, bend a, bend b). Least squares, then the clamp taken into
// account: samples at weight 0 (1) that the fit already predicts at or below 0 (at or above 1) are dropped
// from the next solve (they are exact after the clamp), until the set of samples stops changing; the
// iterate with the smallest clamped RMS is kept. Rank-deficient angles (e.g. a joint that never bends) get
// the minimum-norm solution. Terms below options.term_threshold are pruned (above). Each fitted channel
// becomes one row per kept angle: the constant c is folded into the row of the dominant angle (its
// angle_zero is where the whole channel is at 0 when the other angles are 0), the others get angle_zero = 0
// and angle_one = 1 / gain.
// Errors: no samples, mismatched sizes, non-finite input.
Result<MorphFit> fit_morph_mapping(std::span<const JointAngles> angles, const Eigen::MatrixXd& weights,
                                   std::span<const float> base, const MorphSource& source,
                                   const MorphFitOptions& options = {});

// The proposal for a rig: the fit over rig.samples of the clips that have weight tracks (a sample's
// weights: its Pose::weights when it has #M of them, else the clip's weights at its time), with each
// sample's angles read at `joint`; default_morph_mapping when no clip animates weights.
// Errors: the rig has no morph channels, the joint is not in the skeleton, the fit's errors.
Result<MorphFit> propose_morph_mapping(const Rig& rig, const MorphSource& source, const MorphFitJoint& joint,
                                       const MorphFitOptions& options = {});

}  // namespace tangible
