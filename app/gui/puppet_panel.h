// Pose tab: the reduced rig as a mouse puppet (issue 14) and the keyframe timeline of the take being edited.
//
// In the 3D view, while the tab is shown: an orange handle at the middle of every driven bone (drag: the bone
// turns about its joint so that the handle follows the mouse; Shift+drag: twist about the bone), a cyan
// diamond at every effector (the tip of a device chain, core/puppet/puppet_effectors.h; drag: the chain
// reaches in the view plane; right-click: pin/unpin, pinned ones are red), and a white ring at the root
// (drag: move in the view plane; Shift+drag: turn about the vertical). Ctrl+Z / Ctrl+Shift+Z undo and redo
// every pose and key edit; K sets a key at the current time. Keys go into a keyframe take of the document's
// recorder (app/model/document.h), where the Live tab's sliders' and device's keys land too; this tab's
// Export button is File > Export (app/model/session_export.h).
//
// Issue 27: a rotate drag is an arcball about the joint in screen space (the handle stays under the cursor
// whatever the bone's length), a reach follows the point under the cursor at the effector's depth and says
// when it is out of reach (it stops at the nearest point); a handle at a joint limit (the range of the
// character's sample poses, the kit's end stops) is magenta, with a tooltip naming the bone.
// Issue 26: with no plan (before Reduce, or a character without clips) every deforming bone is a handle and
// chains run between the skeleton's branchings; "Add as sample pose" keeps the pose as a sample pose of the
// project (Workspace::add_hand_pose; undoable), which Reduce uses beside the ticked clips.
//
// Script hooks (app/gui/ui_script.h): points "J3 wing_upper_R" (rotate handles), "tip J5 foot_L" (effectors),
// "root"; values puppet.*; actions puppet.pin, puppet.unpin, puppet.time, puppet.key, puppet.export,
// puppet.add_sample (see the .cpp).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/workspace.h"
#include "core/live/recorder.h"
#include "core/puppet/puppet_hand_plan.h"
#include "core/puppet/puppet_session.h"

namespace tangible::app {

struct PuppetPanelState {
  // What the session was built for (rebuilt when the rig or plan changes).
  std::shared_ptr<const Rig> built_rig;  // held: a new character never has the old one's address
  const Plan* built_plan = nullptr;
  size_t built_plan_parts = 0;
  std::optional<PuppetSession> session;
  // No plan yet (issue 26): the whole skeleton is the puppet (core/puppet/puppet_hand_plan.h), on this plan.
  bool by_hand = false;
  Plan hand_plan;
  std::string error;
  std::vector<int> bone_end;  // per driven bone: the joint at its far end (its handle sits halfway), or -1
  std::vector<std::string> handle_names;  // per driven bone: "J3 wing_upper_R"
  double ground_y = 0.0;                  // lowest bind joint height (the root ring sits there)

  // The drag in progress.
  enum class Drag { kNone, kRotate, kTwist, kReach, kMoveRoot, kTurnRoot };
  Drag drag = Drag::kNone;
  int drag_index = -1;      // driven bone (Retarget index) or effector index
  float drag_depth = 0.0f;  // NDC depth of the grabbed point (the view plane it moves in)
  float drag_start_x = 0.0f, drag_start_y = 0.0f, drag_last_x = 0.0f;
  Eigen::Vector3d drag_start_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d reach_target = Eigen::Vector3d::Zero();
  Trs placement_at_start;
  Eigen::Quaterniond rotate_start = Eigen::Quaterniond::Identity();  // local rotation of the dragged bone
  double last_rotate_degrees = 0.0;          // how far the last rotate/twist drag turned its bone
  double last_reach_error = 0.0;             // |effector - target| / D at the end of the last reach
  bool last_reach_unreachable = false;       // the last reach's target is out of reach (IkResult)
  // Every frame of the last rotate drag: cursor x, y, then the handle's pixel x, y after the turn (view
  // pixels from the 3D view's top-left corner, the core's puppet_project), 4 numbers a frame.
  std::vector<double> rotate_trace;
  int hovered_kind = 0, hovered_index = -1;  // 1 rotate, 2 effector, 3 root

  // Playback of the document's keyframe take (its cursor, keys and undo history are the document's:
  // Document::keys, Document::undo, app/model/key_edits.h).
  bool playing = false;
  bool loop = true;
  float move_to = 0.0f;  // "Move key to" field
};

// Draws the tab (and, over the 3D view, the handles) and handles the mouse and keys; poses the scene.
void draw_puppet_panel(PuppetPanelState& state, Workspace& ws, float side_panel_width, float timeline_height,
                       float ui_scale, double dt_seconds);

}  // namespace tangible::app
