// The Pose tab's drags over the 3D view (puppet_panel_parts.h): rotate and twist a bone, reach with an
// effector, move and turn the root, pin on right click. Each kept edit is one step of the document's undo.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "app/gui/puppet_panel_parts.h"
#include "app/gui/shortcuts.h"
#include "app/model/key_edits.h"
#include "core/rig/transform.h"

namespace tangible::app {

namespace {

// The tooltip of a handle at a joint limit (the handle is magenta): which bones stand at theirs.
void puppet_limit_tooltip(const PuppetPanelState& s, int kind, int index) {
  const PuppetSession& ps = *s.session;
  const Skeleton& sk = s.built_rig->skeleton;
  std::string bones;
  if (kind == 1 && puppet_bone_at_limit(ps, index)) {
    bones = sk.names[ps.retarget().bones[index]];
  } else if (kind == 2 && ps.limit_reached(index)) {
    for (size_t d = 0; d < ps.retarget().bones.size(); ++d) {
      const int b = ps.retarget().bones[d];
      bool above = false;
      for (int j = sk.parents[ps.effectors()[index].joint]; j >= 0 && !above; j = sk.parents[j])
        above = j == b;
      if (above && puppet_bone_at_limit(ps, static_cast<int>(d)))
        bones += (bones.empty() ? "" : ", ") + sk.names[b];
    }
    if (bones.empty()) bones = "a bone above it";
  }
  if (!bones.empty())
    ImGui::SetTooltip(
        "At its joint limit: %s (the range the character's sample poses cover, or the kit's end "
        "stops). The puppet goes no further that way.",
        bones.c_str());
}

}  // namespace

void viewport_puppet_input(PuppetPanelState& s, Document& doc, const PuppetView& v, float ui_scale) {
  ImGuiIO& io = ImGui::GetIO();
  PuppetSession& ps = *s.session;
  const ImVec2 m = io.MousePos;
  const bool in_view = m.x >= v.x0 && m.y >= v.y0 && m.x < v.x0 + v.w && m.y < v.y0 + v.h;
  using Drag = PuppetPanelState::Drag;
  if (s.drag == Drag::kNone) {
    s.hovered_kind = 0;
    if (io.WantCaptureMouse || !in_view || s.playing) return;
    pick_puppet_handle(s, v, m, 10.0f * ui_scale, s.hovered_kind, s.hovered_index);
    if (s.hovered_kind == 0) return;
    io.WantCaptureMouse = true;  // the 3D view's orbit/pan (gui_app.cpp) leaves the mouse to the puppet
    puppet_limit_tooltip(s, s.hovered_kind, s.hovered_index);
    if (shortcut_clicked(Shortcut::kPin) && s.hovered_kind == 2) {
      ps.begin_edit();
      ps.set_pinned(s.hovered_index, !ps.pinned(s.hovered_index));
      if (ps.end_edit()) record_pose_edit(doc, ps);
      return;
    }
    if (!ImGui::IsMouseClicked(0)) return;
    ps.begin_edit();
    s.drag_index = s.hovered_index;
    s.drag_start_x = s.drag_last_x = m.x;
    s.drag_start_y = m.y;
    ImVec2 sp;
    if (s.hovered_kind == 1) {
      s.drag = shortcut_down(Shortcut::kTwistDrag) ? Drag::kTwist : Drag::kRotate;
      s.drag_start_world = puppet_rotate_handle(s, v, s.drag_index);
      s.rotate_start = ps.pose().local[ps.retarget().bones[s.drag_index]].rotation;
      if (s.drag == Drag::kRotate) s.rotate_trace.clear();
    } else if (s.hovered_kind == 2) {
      s.drag = Drag::kReach;
      s.drag_start_world = s.reach_target = ps.effector_position(s.drag_index);
      s.last_reach_unreachable = false;
    } else {
      s.drag = shortcut_down(Shortcut::kTurnRootDrag) ? Drag::kTurnRoot : Drag::kMoveRoot;
      s.drag_start_world = puppet_root_handle(s);
      s.placement_at_start = ps.placement();
    }
    puppet_project(v, s.drag_start_world, sp, &s.drag_depth);
    return;
  }
  io.WantCaptureMouse = true;
  const Eigen::Vector3d mouse_world = puppet_unproject(v, m.x, m.y, s.drag_depth);
  const Eigen::Vector3d grab_world = puppet_unproject(v, s.drag_start_x, s.drag_start_y, s.drag_depth);
  const Eigen::Vector3d target = s.drag_start_world + (mouse_world - grab_world);
  const Eigen::Vector2d cursor = v.to_view(m);
  switch (s.drag) {
    case Drag::kRotate: {
      // Arcball about the joint in screen space (core/puppet/puppet_drag.h): the handle lands under the
      // cursor whatever the bone's length (off the sphere's disc: on its silhouette, nearest the cursor).
      const int bone = ps.retarget().bones[s.drag_index];
      const std::optional<Eigen::Quaterniond> turn = puppet_rotate_drag(
          v.camera, ps.joint_position(bone), puppet_rotate_handle(s, v, s.drag_index), cursor);
      if (turn) ps.rotate_driven(s.drag_index, *turn);
      s.last_rotate_degrees =
          quat_angle(s.rotate_start, ps.pose().local[bone].rotation) * 180.0 / std::numbers::pi;
      if (const auto at = tangible::puppet_project(v.camera, puppet_rotate_handle(s, v, s.drag_index)))
        s.rotate_trace.insert(s.rotate_trace.end(), {cursor.x(), cursor.y(), at->x(), at->y()});
      break;
    }
    case Drag::kTwist: {
      const int bone = ps.retarget().bones[s.drag_index];
      const Eigen::Vector3d o = ps.joint_position(bone);
      Eigen::Vector3d axis = puppet_rotate_handle(s, v, s.drag_index) - o;
      if (axis.norm() < 1e-9) axis = ps.world()[bone].block<3, 1>(0, 0);
      const double angle = 0.01 * (m.x - s.drag_last_x) / ui_scale;
      s.drag_last_x = m.x;
      if (angle != 0.0)
        ps.rotate_driven(s.drag_index, Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())));
      s.last_rotate_degrees =
          quat_angle(s.rotate_start, ps.pose().local[bone].rotation) * 180.0 / std::numbers::pi;
      break;
    }
    case Drag::kReach: {
      // The point under the cursor at the effector's depth (the plane through it facing the camera).
      if (const auto t = puppet_reach_target(v.camera, ps.effector_position(s.drag_index), cursor))
        s.reach_target = *t;
      const IkResult r = ps.reach(s.drag_index, s.reach_target);
      s.last_reach_unreachable = r.unreachable;
      s.last_reach_error = (ps.effector_position(s.drag_index) - s.reach_target).norm() / ps.diagonal();
      break;
    }
    case Drag::kMoveRoot: {
      Trs p = s.placement_at_start;
      p.translation += target - s.drag_start_world;
      ps.set_placement(p);
      break;
    }
    case Drag::kTurnRoot: {
      Trs p = s.placement_at_start;
      const double yaw = 0.01 * (m.x - s.drag_start_x) / ui_scale;
      const Eigen::Quaterniond turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
      // Turn about the first root's position (it stays where it is).
      const std::vector<int> roots = s.built_rig->skeleton.roots();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      if (!roots.empty()) {  // the root's offset from the placement origin, at the start of the drag
        const Eigen::Vector3d bind_offset =
            ps.placement().rotation.conjugate() *
            (ps.pose().local[roots[0]].translation - ps.placement().translation);
        b = s.placement_at_start.rotation * bind_offset;
      }
      p.rotation = (turn * s.placement_at_start.rotation).normalized();
      p.translation = s.placement_at_start.translation + b - turn * b;
      ps.set_placement(p);
      break;
    }
    case Drag::kNone:
      break;
  }
  if (s.drag == Drag::kReach) puppet_limit_tooltip(s, 2, s.drag_index);
  if (s.drag == Drag::kRotate || s.drag == Drag::kTwist) puppet_limit_tooltip(s, 1, s.drag_index);
  if (!ImGui::IsMouseDown(0)) {
    // Release: let the reach settle on the filled pose (the drag solved a few steps per frame).
    if (s.drag == Drag::kReach) {
      for (int i = 0; i < 8; ++i) {
        const IkResult r = ps.reach(s.drag_index, s.reach_target);
        s.last_reach_unreachable = r.unreachable;
        if (r.converged && r.iterations <= 1) break;
      }
      s.last_reach_error = (ps.effector_position(s.drag_index) - s.reach_target).norm() / ps.diagonal();
      if (s.last_reach_unreachable) doc.message = "out of reach: stopped at the nearest point";
    } else if (!ps.pins().empty()) {
      for (int i = 0; i < 4; ++i)
        ps.hold_pins(s.drag == Drag::kRotate || s.drag == Drag::kTwist ? s.drag_index : -1);
    }
    if (ps.end_edit()) record_pose_edit(doc, ps);
    s.drag = Drag::kNone;
  }
}

}  // namespace tangible::app
