// The Pose tab's parts (puppet_panel.h), shared by its files: the 3D view's projection and the handles'
// places (puppet_handles.cpp), the drags over the view (puppet_drag.cpp) and the keyframe timeline
// (puppet_timeline.cpp). Internal to app/gui/.
#pragma once

#include <imgui.h>

#include <glm/glm.hpp>
#include <string>

#include "app/gui/puppet_panel.h"
#include "app/model/document.h"
#include "core/puppet/puppet_drag.h"

namespace tangible::app {

// The 3D view's rectangle (ImGui points) and its projection; `camera` is the same camera for the core's
// drag math (core/puppet/puppet_drag.h: pixels from the view's top-left corner, i.e. window point - (x0,
// y0)).
struct PuppetView {
  float x0 = 0, y0 = 0, w = 1, h = 1;
  glm::mat4 pv{1.0f}, inverse{1.0f};
  PuppetCamera camera;
  float ui_scale = 1.0f;
  Eigen::Vector2d to_view(ImVec2 p) const { return {p.x - x0, p.y - y0}; }  // window point -> view pixel
};

PuppetView puppet_view(const Workspace& ws, float side_panel_width, float timeline_height, float ui_scale);
// World point -> view point (ImGui points) and NDC depth; false behind the camera.
bool puppet_project(const PuppetView& v, const Eigen::Vector3d& p, ImVec2& out, float* depth = nullptr);
// View point at NDC depth -> world point (the plane through the grabbed point, facing the camera).
Eigen::Vector3d puppet_unproject(const PuppetView& v, float x, float y, float depth);
// Where driven bone d's rotate handle sits: on the bone's line from its joint, halfway along the bone, but at
// least kPuppetLeverPixels (x ui_scale) from the joint at the joint's depth, so that a short bone has a lever
// long enough to turn it (the rotate drag keeps the handle under the cursor on the ball of that radius about
// the joint). And the root ring.
inline constexpr double kPuppetLeverPixels = 40.0;
Eigen::Vector3d puppet_rotate_handle(const PuppetPanelState& s, const PuppetView& v, int d);
Eigen::Vector3d puppet_root_handle(const PuppetPanelState& s);
std::string puppet_effector_point_name(const PuppetEffector& e);  // "tip foot_L"
// The handle under the mouse: kind 2 effector, 1 rotate, 3 root (in that priority), or 0.
void pick_puppet_handle(const PuppetPanelState& s, const PuppetView& v, ImVec2 mouse, float radius, int& kind,
                        int& index);
// Whether driven bone d stands at or beyond its joint limit now (by more than 1e-3 rad; false without
// limits).
bool puppet_bone_at_limit(const PuppetSession& ps, int d);
// The handles over the 3D view.
void draw_puppet_handles(const PuppetPanelState& s, const PuppetView& v, float ui_scale);
// The mouse over the 3D view: hover, pin (right click), the drags; each kept edit is one undo step of `doc`.
void viewport_puppet_input(PuppetPanelState& s, Document& doc, const PuppetView& v, float ui_scale);
// K: the puppet's pose as a key at the document's cursor.
void puppet_set_key_now(PuppetPanelState& s, Document& doc, const Workspace& ws);
// Moves the cursor and shows the take there (the puppet continues from the interpolated pose).
void puppet_scrub_to(PuppetPanelState& s, Document& doc, double time);
// The Keyframes section: cursor, Key, Play, the key list and the export.
void draw_puppet_keyframes(PuppetPanelState& s, Document& doc, Workspace& ws);

}  // namespace tangible::app
