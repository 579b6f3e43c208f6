// The Pose tab's parts (puppet_panel.h), shared by its files: the 3D view's projection and the handles'
// places (puppet_handles.cpp), the drags over the view (puppet_drag.cpp) and the keyframe timeline
// (puppet_timeline.cpp). Internal to app/gui/.
#pragma once

#include <imgui.h>

#include <glm/glm.hpp>
#include <string>

#include "app/gui/puppet_panel.h"
#include "app/model/document.h"

namespace tangible::app {

// The 3D view's rectangle (ImGui points) and its projection.
struct PuppetView {
  float x0 = 0, y0 = 0, w = 1, h = 1;
  glm::mat4 pv{1.0f}, inverse{1.0f};
};

PuppetView puppet_view(const Workspace& ws, float side_panel_width, float timeline_height, float ui_scale);
// World point -> view point (ImGui points) and NDC depth; false behind the camera.
bool puppet_project(const PuppetView& v, const Eigen::Vector3d& p, ImVec2& out, float* depth = nullptr);
// View point at NDC depth -> world point (the plane through the grabbed point, facing the camera).
Eigen::Vector3d puppet_unproject(const PuppetView& v, float x, float y, float depth);
// Where driven bone d's rotate handle sits (halfway along the bone), and the root ring.
Eigen::Vector3d puppet_rotate_handle(const PuppetPanelState& s, int d);
Eigen::Vector3d puppet_root_handle(const PuppetPanelState& s);
std::string puppet_effector_point_name(const PuppetEffector& e);  // "tip foot_L"
// The handle under the mouse: kind 2 effector, 1 rotate, 3 root (in that priority), or 0.
void pick_puppet_handle(const PuppetPanelState& s, const PuppetView& v, ImVec2 mouse, float radius, int& kind,
                        int& index);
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
