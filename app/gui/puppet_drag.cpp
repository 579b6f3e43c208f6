// The Pose tab's drags over the 3D view (puppet_panel_parts.h): rotate and twist a bone, reach with an
// effector, move and turn the root, pin on right click. Each kept edit is one step of the document's undo.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "app/gui/puppet_panel_parts.h"
#include "app/model/key_edits.h"
#include "core/rig/transform.h"

namespace tangible::app {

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
    if (ImGui::IsMouseClicked(1) && s.hovered_kind == 2) {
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
      s.drag = io.KeyShift ? Drag::kTwist : Drag::kRotate;
      s.drag_start_world = puppet_rotate_handle(s, s.drag_index);
      s.rotate_start = ps.pose().local[ps.retarget().bones[s.drag_index]].rotation;
    } else if (s.hovered_kind == 2) {
      s.drag = Drag::kReach;
      s.drag_start_world = ps.effector_position(s.drag_index);
    } else {
      s.drag = io.KeyShift ? Drag::kTurnRoot : Drag::kMoveRoot;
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
  switch (s.drag) {
    case Drag::kRotate: {
      const int bone = ps.retarget().bones[s.drag_index];
      const Eigen::Vector3d o = ps.joint_position(bone);
      const Eigen::Vector3d from = puppet_rotate_handle(s, s.drag_index) - o, to = target - o;
      if (from.norm() > 1e-9 && to.norm() > 1e-9) ps.rotate_driven(s.drag_index, from_two_vectors(from, to));
      s.last_rotate_degrees =
          quat_angle(s.rotate_start, ps.pose().local[bone].rotation) * 180.0 / std::numbers::pi;
      break;
    }
    case Drag::kTwist: {
      const int bone = ps.retarget().bones[s.drag_index];
      const Eigen::Vector3d o = ps.joint_position(bone);
      Eigen::Vector3d axis = puppet_rotate_handle(s, s.drag_index) - o;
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
      s.reach_target = target;
      ps.reach(s.drag_index, target);
      s.last_reach_error = (ps.effector_position(s.drag_index) - target).norm() / ps.diagonal();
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
  if (!ImGui::IsMouseDown(0)) {
    // Release: let the reach settle on the filled pose (the drag solved a few steps per frame).
    if (s.drag == Drag::kReach) {
      for (int i = 0; i < 8; ++i) {
        const IkResult r = ps.reach(s.drag_index, s.reach_target);
        if (r.converged && r.iterations <= 1) break;
      }
      s.last_reach_error = (ps.effector_position(s.drag_index) - s.reach_target).norm() / ps.diagonal();
    } else if (!ps.pins().empty()) {
      for (int i = 0; i < 4; ++i)
        ps.hold_pins(s.drag == Drag::kRotate || s.drag == Drag::kTwist ? s.drag_index : -1);
    }
    if (ps.end_edit()) record_pose_edit(doc, ps);
    s.drag = Drag::kNone;
  }
}

}  // namespace tangible::app
