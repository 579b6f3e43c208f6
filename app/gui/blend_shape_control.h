// BlendShapeControl: the morph weights (blend shapes, core/rig/morph_targets.h) of every pose the window
// shows (issue 18). One object per open character, owned by the Workspace; the Blend shapes panel edits it,
// the project file stores its mapping. No ImGui, no GL: the window's panels call it, tests can too.
//
// The weights of a pose on screen, in this order (each stage overwrites the channels it drives):
//   1. the pose's own weights: a clip's (sample_clip_weights), a take's, or the defaults when it has none;
//   2. the mapping (core/device/morph_mapping.h), evaluated every frame on the angles of its sources:
//        kSlider     the panel's slider sets (`sliders`, radians),
//        kPoseJoint  the local rotation of a skeleton joint of the pose on screen, relative to bind,
//        kPlanJoint  what the plan's joint part reads off the pose on screen (the puppet's, the device's:
//                    both pose the bone the part drives, so the pose carries the part's angles),
//        kFreeJoint  a joint part plugged beside the plan (`free_joints`, set by the Live tab from the live
//                    session; angles 0 while none is bound);
//   3. pinned channels: a channel whose weight slider the user moved keeps that weight until released.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/device/joint_angles.h"
#include "core/device/morph_mapping.h"
#include "core/device/plan.h"
#include "core/rig/pose.h"
#include "core/rig/rig.h"

namespace tangible::app {

// A character with blend shapes and nothing to reduce: no skin (the importer's morph-only rig,
// ImportReport::morph_only). The window's reduction steps say so instead of failing.
bool morph_only(const Rig& rig);

// Channel `channel`'s target name (morph_targets.h: the groups' targets in order); "" when out of range.
std::string morph_channel_name(const SkinnedMesh& mesh, int channel);

class BlendShapeControl {
 public:
  // A new character (nullptr: none): no mapping, nothing pinned, every slider at 0.
  void reset(const Rig* rig);
  int channel_count() const { return static_cast<int>(shown_.size()); }

  // Stages 1-3 on `pose` (its local transforms are those of the skeleton, pose.weights its own weights or
  // empty); writes pose.weights (#M) when the rig has channels, else leaves it empty. `plan` is the plan
  // on screen (kPlanJoint sources), or null. Remembers the result as shown().
  void apply(const Rig& rig, const Plan* plan, Pose& pose);
  // The weights applied last (#M, channel order): what the character shows, what a key records.
  const std::vector<float>& shown() const { return shown_; }
  // Each mapping source's angles at the last apply (#S, radians; zero for a source that cannot be read).
  const std::vector<JointAngles>& source_angles() const { return source_angles_; }

  // The mapping (edited by the panel; saved in the project). Call mapping_changed() after editing it.
  MorphMapping mapping;
  void mapping_changed();
  // Checks the mapping again against a new plan (its kPlanJoint sources must name joint parts of it), without
  // marking it edited; the Workspace calls it when a reduction brings a plan.
  void plan_changed(const Plan* plan);
  // check_morph_mapping's message for the mapping as it is ("" = fine); a mapping with an error is not
  // applied (the weights stay those of stages 1 and 3).
  const std::string& mapping_error() const { return mapping_error_; }
  // A project's mapping: checked against the rig; on error the mapping stays empty and the message names
  // `where`.
  Status restore(const Rig& rig, const Plan* plan, const MorphMapping& saved, const std::string& where);
  bool unsaved = false;  // the mapping changed since the last save or open

  // Angles of the device's free joints (kFreeJoint sources), DeviceBinding::free_joints order (radians);
  // the Live tab sets them every frame from its session, empty when no device is bound.
  std::vector<JointAngles> free_joints;

  // Slider sets (kSlider sources): sliders[i] are the four angles of slider source index i (radians).
  std::vector<JointAngles> sliders;
  JointAngles& slider(int index);  // grows the list as needed

  // Stage 3.
  void pin(int channel, float weight);  // clamped to [0, 1]
  void release(int channel);
  void release_all();
  bool pinned(int channel) const;
  int pinned_count() const;

  // "Propose from clips": fits the mapping of `source` (read at `joint`) to the clips that animate weights
  // (propose_morph_mapping), replacing that source's rows and keeping the others. The fit is remembered
  // (last_fit) for its RMS error.
  Status propose(const Rig& rig, const MorphSource& source, const MorphFitJoint& joint);
  const std::optional<MorphFit>& last_fit() const { return last_fit_; }

 private:
  JointAngles read_source(const Rig& rig, const Plan* plan, const MorphSource& source, const Pose& pose) const;
  int rig_channels_ = 0;
  std::vector<float> shown_;
  std::vector<JointAngles> source_angles_;
  std::vector<uint8_t> pinned_;
  std::vector<float> pinned_weight_;
  std::string mapping_error_;
  std::optional<MorphFit> last_fit_;
};

// The index of `source` in mapping.sources, appending it when absent.
int find_or_add_morph_source(MorphMapping& mapping, const MorphSource& source);
// Removes rows naming source `index` and the source itself (later rows' indices shift down).
void remove_morph_source(MorphMapping& mapping, int index);

}  // namespace tangible::app
