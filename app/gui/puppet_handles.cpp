// The Pose tab's 3D view: its projection, where the handles sit, which one is under the mouse, and their
// drawing (puppet_panel_parts.h).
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
#include "core/rig/transform.h"

namespace tangible::app {

PuppetView puppet_view(const Workspace& ws, float side_panel_width, float timeline_height, float ui_scale) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  PuppetView v;
  v.x0 = vp->Pos.x + side_panel_width * ui_scale;
  v.y0 = vp->WorkPos.y;
  v.w = std::max(vp->Pos.x + vp->Size.x - v.x0, 1.0f);
  v.h = std::max(vp->Pos.y + vp->Size.y - timeline_height * ui_scale - v.y0, 1.0f);
  v.pv = ws.camera.projection(v.w / v.h) * ws.camera.view();
  v.inverse = glm::inverse(v.pv);
  const glm::mat4 view = ws.camera.view(), projection = ws.camera.projection(v.w / v.h);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {  // glm is column-major: m[column][row]
      v.camera.view(r, c) = view[c][r];
      v.camera.projection(r, c) = projection[c][r];
    }
  v.camera.size = Eigen::Vector2d(v.w, v.h);
  v.ui_scale = ui_scale;
  return v;
}

bool puppet_project(const PuppetView& v, const Eigen::Vector3d& p, ImVec2& out, float* depth) {
  const glm::vec4 c =
      v.pv * glm::vec4(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 1.0f);
  if (c.w <= 1e-6f) return false;
  const glm::vec3 ndc = glm::vec3(c) / c.w;
  out = ImVec2(v.x0 + (ndc.x + 1.0f) * 0.5f * v.w, v.y0 + (1.0f - ndc.y) * 0.5f * v.h);
  if (depth) *depth = ndc.z;
  return true;
}

Eigen::Vector3d puppet_unproject(const PuppetView& v, float x, float y, float depth) {
  const glm::vec4 ndc((x - v.x0) / v.w * 2.0f - 1.0f, 1.0f - (y - v.y0) / v.h * 2.0f, depth, 1.0f);
  const glm::vec4 w = v.inverse * ndc;
  return Eigen::Vector3d(w.x / w.w, w.y / w.w, w.z / w.w);
}

Eigen::Vector3d puppet_rotate_handle(const PuppetPanelState& s, const PuppetView& v, int d) {
  const PuppetSession& ps = *s.session;
  const Eigen::Vector3d o = ps.joint_position(ps.retarget().bones[d]);
  if (s.bone_end[d] < 0) return o;
  const Eigen::Vector3d along = ps.joint_position(s.bone_end[d]) - o;
  const double length = along.norm();
  if (!(length > 1e-12)) return o;
  double lever = 0.5 * length;
  // World length of a pixel at the joint's depth: project a step along the camera's right axis.
  const Eigen::Vector3d right = v.camera.view.block<1, 3>(0, 0).transpose();
  const auto a = tangible::puppet_project(v.camera, o),
             b = tangible::puppet_project(v.camera, o + length * right.normalized());
  if (a && b && (*b - *a).norm() > 1e-9)
    lever = std::max(lever, kPuppetLeverPixels * v.ui_scale * length / (*b - *a).norm());
  return o + along * (lever / length);
}

Eigen::Vector3d puppet_root_handle(const PuppetPanelState& s) {
  const PuppetSession& ps = *s.session;
  const std::vector<int> roots = ps.pose().local.empty() ? std::vector<int>{} : s.built_rig->skeleton.roots();
  Eigen::Vector3d p = roots.empty() ? Eigen::Vector3d::Zero() : ps.joint_position(roots[0]);
  p.y() = s.ground_y + ps.placement().translation.y();
  return p;
}

std::string puppet_effector_point_name(const PuppetEffector& e) { return "tip " + e.name; }

void pick_puppet_handle(const PuppetPanelState& s, const PuppetView& v, ImVec2 mouse, float radius, int& kind,
                        int& index) {
  kind = 0;
  index = -1;
  float best = radius * radius;
  const auto consider = [&](int k, int i, const Eigen::Vector3d& p, float bias) {
    ImVec2 sp;
    if (!puppet_project(v, p, sp)) return;
    const float d2 = (sp.x - mouse.x) * (sp.x - mouse.x) + (sp.y - mouse.y) * (sp.y - mouse.y) - bias;
    if (d2 < best) best = d2, kind = k, index = i;
  };
  const PuppetSession& ps = *s.session;
  for (size_t e = 0; e < ps.effectors().size(); ++e)
    consider(2, static_cast<int>(e), ps.effector_position(static_cast<int>(e)), 4.0f);
  for (size_t d = 0; d < s.bone_end.size(); ++d)
    consider(1, static_cast<int>(d), puppet_rotate_handle(s, v, static_cast<int>(d)), 0.0f);
  consider(3, 0, puppet_root_handle(s), 0.0f);
}

bool puppet_bone_at_limit(const PuppetSession& ps, int d) {
  if (ps.joint_limits().empty() || d < 0 || d >= static_cast<int>(ps.retarget().bones.size())) return false;
  const int bone = ps.retarget().bones[d];
  return puppet_limit_excess(ps.joint_limits(), bone, ps.pose().local[bone].rotation)
             .lpNorm<Eigen::Infinity>() > 1e-3;
}

void draw_puppet_handles(const PuppetPanelState& s, const PuppetView& v, float ui_scale) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const PuppetSession& ps = *s.session;
  const float r = 6.0f * ui_scale;
  using Drag = PuppetPanelState::Drag;
  const auto active = [&](int kind, int index) {
    const bool dragging = (kind == 1 && (s.drag == Drag::kRotate || s.drag == Drag::kTwist)) ||
                          (kind == 2 && s.drag == Drag::kReach) ||
                          (kind == 3 && (s.drag == Drag::kMoveRoot || s.drag == Drag::kTurnRoot));
    return dragging ? index == s.drag_index || kind == 3 : s.hovered_kind == kind && s.hovered_index == index;
  };
  // Root ring.
  ImVec2 p;
  if (puppet_project(v, puppet_root_handle(s), p)) {
    dl->AddCircle(p, 2.2f * r, active(3, 0) ? IM_COL32(255, 255, 120, 255) : IM_COL32(235, 235, 235, 200), 24,
                  2.0f * ui_scale);
    if (active(3, 0))
      dl->AddText(ImVec2(p.x + 3 * r, p.y - r), IM_COL32_WHITE, "root (drag: move, Shift: turn)");
  }
  for (size_t d = 0; d < s.bone_end.size(); ++d) {
    ImVec2 o, h;
    if (!puppet_project(v, ps.joint_position(ps.retarget().bones[d]), o) ||
        !puppet_project(v, puppet_rotate_handle(s, v, static_cast<int>(d)), h))
      continue;
    const bool a = active(1, static_cast<int>(d));
    // At its joint limit: magenta with a white ring (and the label says so).
    const bool limit = puppet_bone_at_limit(ps, static_cast<int>(d));
    dl->AddLine(o, h, IM_COL32(255, 150, 40, 160), 1.5f * ui_scale);
    const ImU32 fill = limit ? IM_COL32(230, 60, 230, 240)
                       : a   ? IM_COL32(255, 220, 120, 255)
                             : IM_COL32(255, 140, 30, 230);
    dl->AddCircleFilled(h, a ? 1.4f * r : r, fill, 16);
    dl->AddCircle(h, a ? 1.4f * r : r, limit ? IM_COL32_WHITE : IM_COL32(40, 20, 0, 255), 16,
                  (limit ? 2.0f : 1.0f) * ui_scale);
    if (a)
      dl->AddText(ImVec2(h.x + 2 * r, h.y - r), IM_COL32_WHITE,
                  (s.handle_names[d] + (limit ? " (at its limit)" : "")).c_str());
  }
  for (size_t e = 0; e < ps.effectors().size(); ++e) {
    ImVec2 c;
    if (!puppet_project(v, ps.effector_position(static_cast<int>(e)), c)) continue;
    const bool pinned = ps.pinned(static_cast<int>(e));
    const bool a = active(2, static_cast<int>(e));
    // A bone of its chain at its joint limit: magenta with a white outline (red stays for pinned).
    const bool limit = ps.limit_reached(static_cast<int>(e));
    const float k = a ? 1.5f * r : 1.1f * r;
    const ImVec2 q[4] = {{c.x, c.y - k}, {c.x + k, c.y}, {c.x, c.y + k}, {c.x - k, c.y}};
    dl->AddConvexPolyFilled(q, 4,
                            pinned  ? IM_COL32(230, 40, 40, 240)
                            : limit ? IM_COL32(230, 60, 230, 240)
                                    : IM_COL32(40, 210, 230, 230));
    dl->AddPolyline(q, 4, limit ? IM_COL32_WHITE : IM_COL32(0, 0, 0, 255), ImDrawFlags_Closed,
                    (limit ? 2.0f : 1.0f) * ui_scale);
    if (a || pinned || limit) {
      const std::string label = ps.effectors()[e].name + (pinned ? " (pinned)" : "") +
                                (limit ? " (at a joint limit)" : "") +
                                (a && s.drag == Drag::kReach && s.last_reach_unreachable
                                     ? " - out of reach: stopped at the nearest point"
                                     : "");
      dl->AddText(ImVec2(c.x + 2 * r, c.y - r), IM_COL32_WHITE, label.c_str());
    }
  }
  if (s.drag == Drag::kReach) {
    ImVec2 t;
    if (puppet_project(v, s.reach_target, t))
      dl->AddCircle(t, 0.7f * r, IM_COL32(255, 255, 255, 255), 12, 1.5f * ui_scale);
  }
}

}  // namespace tangible::app
