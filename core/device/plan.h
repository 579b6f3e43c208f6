// Plan: the device that the reduction designed for a rig and a kit, as plain data (io/plan_json writes
// and reads it; docs/plan-format.md documents the file).
//
// Frames and the retargeting contract (used by the reduction, retargeting, the simulator and live mode):
//   * every physical part has a frame with its axis along +x;
//   * a joint part's rotation R (from its four angles, see joint_angles.h) turns its outlet relative to
//     its inlet;
//   * the local rotation of the bone a joint part drives is  q_bone = pre * R * post  (both constant),
//     so a device pose maps to a rig pose by two quaternion products per joint;
//   * splitters are rigid: `orientation` is the splitter frame in the frame of the outlet it plugs into,
//     and outlet k of a splitter of type T adds outlet_rotation(T, k) (kit.h);
//   * bones without a joint keep their bind local rotation; top-most joints take their global
//     placement from outside (the sample pose, or the user's root gizmo in live mode).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/kit.h"

namespace tangible {

enum class PartKind { kJoint, kSplitter };

struct PlanPart {
  PartKind kind = PartKind::kJoint;
  std::string label;      // "J1", "S1", ...; phantom splitters "P1", ...
  int parent = -1;        // index into Plan::parts; -1 for the base part
  int parent_outlet = 0;  // outlet of the parent splitter this part plugs into (0 below a joint)
  int joint = -1;         // skeleton joint: the bone a joint drives, or the branching node a splitter sits on
  int splitter_type = -1;  // index into Kit::splitters; -1 for joints and phantoms
  bool phantom = false;    // single-outlet stand-in splitter: not a physical part
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();    // splitters
  Eigen::Quaterniond pre = Eigen::Quaterniond::Identity();            // joints: q_bone = pre * R * post
  Eigen::Quaterniond post = Eigen::Quaterniond::Identity();           // joints ("rest offset")
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();  // joints: R at the bind pose
};

struct PlanSample {
  int clip = -1;  // index into Rig::clips
  std::string clip_name;
  double time = 0.0;            // seconds
  double error = 0.0;           // fitted objective of this pose (docs/plan-format.md)
  double position_error = 0.0;  // RMS joint-position error / bind diagonal, deforming joints
  std::vector<Eigen::Quaterniond> device_rotations;  // #parts: R of each joint part (identity for splitters)
  std::vector<Eigen::Quaterniond> local_rotations;   // #J: device-reached local rotation of every joint
};

// A root joint outside the device tree ("satellite", e.g. feet hung off the armature) that follows a
// device-tree joint rigidly, keeping its bind offset (docs/reduction.md).
struct PlanAttachment {
  int joint = -1;   // skeleton joint (a root)
  int anchor = -1;  // skeleton joint it follows
};

struct PlanTimings {
  double joints_seconds = 0, splitters_seconds = 0, local_search_seconds = 0, total_seconds = 0;
};

struct Plan {
  std::string rig_path;
  std::string rig_sha256;
  Kit kit;
  std::vector<PlanPart> parts;  // parents before children
  std::vector<PlanSample> samples;
  double error_total = 0.0;           // sum of PlanSample::error
  double error_rigid = 0.0;           // the same with no joints at all
  double position_error_total = 0.0;  // RMS over samples of position_error
  double position_error_rigid = 0.0;
  double local_search_gain = 0.0;              // error_total before local search minus after
  std::vector<PlanAttachment> attachments;     // satellite roots and their anchors
  double position_error_attached_total = 0.0;  // position_error_total with satellites on their anchors
  double position_error_attached_rigid = 0.0;
  int samples_available = 0;  // sample poses of the rig (samples holds the ones used)
  PlanTimings timings;
  // #J glTF node of every skeleton joint, in joint order (the file's skeleton.joints); empty when the plan
  // was made in memory and never read. When known, validate_plan checks joint indices against it.
  std::vector<int> joint_nodes;
  // What io::read_plan noticed but accepted (e.g. a rig.sha256 that is not the rig file's), one line each.
  std::vector<std::string> warnings;

  int joint_part_count() const;
  // Part index that drives skeleton joint `joint`, or -1.
  int part_driving(int joint) const;
};

// validate_plan: the rules every plan obeys (docs/plan-format.md, "Parts"), in one place. io::read_plan calls
// it once; consumers (device_layout, assembly_steps, retargeting, the simulator) rely on them and do not
// check again. A plan made in memory (the reduction, tests) satisfies them by construction.
//   - at least one part; parents come before children; only parts[0] has parent -1;
//   - a joint part drives a joint (>= 0), a splitter sits on a joint or -1; when joint_nodes is known every
//     joint index is below its size; a joint is never a phantom;
//   - a physical splitter's type is in the kit (a phantom's type is -1 or in the kit);
//   - parent_outlet is an outlet of the parent (a joint or a phantom has one, outlet 0);
//   - with phantoms removed, exactly one base, and no two physical parts share an outlet;
//   - a sample has one device rotation per part (or none) and, when joint_nodes is known, one local
//     rotation per joint; attachments name joints.
// The message names the field as the file spells it, e.g. "parts[3].parent_outlet: 4 is not an outlet of
// part 1"; io::read_plan puts the file name in front.
Status validate_plan(const Plan& plan);

}  // namespace tangible
