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

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/device/kit.h"

namespace tangible {

enum class PartKind { kJoint, kSplitter };

struct PlanPart {
  PartKind kind = PartKind::kJoint;
  std::string label;        // "J1", "S1", ...; phantom splitters "P1", ...
  int parent = -1;          // index into Plan::parts; -1 for the base part
  int parent_outlet = 0;    // outlet of the parent splitter this part plugs into (0 below a joint)
  int joint = -1;           // skeleton joint: the bone a joint drives, or the branching node a splitter sits on
  int splitter_type = -1;   // index into Kit::splitters; -1 for joints and phantoms
  bool phantom = false;     // single-outlet stand-in splitter: not a physical part
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();    // splitters
  Eigen::Quaterniond pre = Eigen::Quaterniond::Identity();            // joints: q_bone = pre * R * post
  Eigen::Quaterniond post = Eigen::Quaterniond::Identity();           // joints ("rest offset")
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();  // joints: R at the bind pose
};

struct PlanSample {
  int clip = -1;       // index into Rig::clips
  std::string clip_name;
  double time = 0.0;   // seconds
  double error = 0.0;        // fitted objective of this pose (docs/plan-format.md)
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
  double error_total = 0.0;     // sum of PlanSample::error
  double error_rigid = 0.0;     // the same with no joints at all
  double position_error_total = 0.0;  // RMS over samples of position_error
  double position_error_rigid = 0.0;
  double local_search_gain = 0.0;     // error_total before local search minus after
  std::vector<PlanAttachment> attachments;      // satellite roots and their anchors
  double position_error_attached_total = 0.0;   // position_error_total with satellites on their anchors
  double position_error_attached_rigid = 0.0;
  int samples_available = 0;                    // sample poses of the rig (samples holds the ones used)
  PlanTimings timings;

  int joint_part_count() const;
  // Part index that drives skeleton joint `joint`, or -1.
  int part_driving(int joint) const;
};

}  // namespace tangible
