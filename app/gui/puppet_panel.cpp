// Pose tab (see puppet_panel.h): the puppet built for the character and plan, its script hooks, and the tab
// itself. The view and handles: puppet_handles.cpp; the drags: puppet_drag.cpp; the keys:
// puppet_timeline.cpp.
#include "app/gui/puppet_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "app/gui/document_actions.h"
#include "app/gui/puppet_panel_parts.h"
#include "app/gui/shortcuts.h"
#include "app/gui/ui_script.h"
#include "app/model/key_edits.h"
#include "core/puppet/puppet_limits.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"

namespace tangible::app {

namespace {

void rebuild_puppet_session(PuppetPanelState& s, Workspace& ws) {
  std::shared_ptr<const Rig> held = ws.has_character() ? ws.rig_ptr() : nullptr;
  const Rig* rig = held.get();
  const Plan* plan = ws.plan ? &*ws.plan : nullptr;
  const size_t parts = plan ? plan->parts.size() : 0;
  if (held == s.built_rig && plan == s.built_plan && parts == s.built_plan_parts) return;
  // The pose edits of the old puppet go with it (the document's key edits stay).
  if (ws.doc()) ws.doc()->undo.forget(EditKind::kPose);
  s.built_rig = std::move(held);
  s.built_plan = plan;
  s.built_plan_parts = parts;
  s.session.reset();
  s.error.clear();
  s.drag = PuppetPanelState::Drag::kNone;
  s.playing = false;
  s.by_hand = false;
  if (!rig || morph_only(*rig)) return;
  // No plan: every deforming bone is a handle (pose by hand, then design: issue 26).
  auto made = plan ? PuppetSession::create(*rig, *plan) : make_hand_puppet(*rig, s.hand_plan);
  if (!made) {
    s.error = made.error();
    return;
  }
  s.by_hand = !plan;
  if (!plan) plan = &s.hand_plan;
  s.session.emplace(std::move(*made));
  const Skeleton& sk = rig->skeleton;
  const auto children = sk.children();
  const Retarget& rt = s.session->retarget();
  s.bone_end.assign(rt.bones.size(), -1);
  s.handle_names.assign(rt.bones.size(), "");
  Matrix4dVector bind_world;
  forward_kinematics(sk, bind_pose(sk), bind_world);
  for (size_t d = 0; d < rt.bones.size(); ++d) {
    const int b = rt.bones[d];
    // The far end: the child that leads to the most joints below (the bone's main continuation).
    int best = -1;
    size_t best_count = 0;
    for (int c : children[b]) {
      size_t count = 1;
      for (int j = c + 1; j < sk.joint_count(); ++j) {
        int a = sk.parents[j];
        while (a > c) a = sk.parents[a];
        count += a == c;
      }
      if (best < 0 || count > best_count) best = c, best_count = count;
    }
    s.bone_end[d] = best;
    s.handle_names[d] = plan->parts[rt.parts[d]].label + " " + sk.names[b];
  }
  s.ground_y = 0.0;
  bool first = true;
  for (const Eigen::Matrix4d& m : bind_world) {
    s.ground_y = first ? m(1, 3) : std::min(s.ground_y, m(1, 3));
    first = false;
  }
}

int find_puppet_effector(const PuppetSession& ps, const std::string& name) {
  for (size_t e = 0; e < ps.effectors().size(); ++e)
    if (ps.effectors()[e].name == name || puppet_effector_point_name(ps.effectors()[e]) == name)
      return static_cast<int>(e);
  return -1;
}

// The Pose tab's export is the document's one export (File > Export); `path` "" : to the document's export
// path, else to that file (the document's path stays).
std::string puppet_export(Workspace& ws, const std::string& path) {
  const std::string line = export_document(ws, path);
  return last_export_ok(ws) ? std::string() : line;
}

// "Add as sample pose": the puppet's pose joins the project's sample poses (one undo step of the document).
bool puppet_add_sample_pose(PuppetPanelState& s, Workspace& ws) {
  Document& doc = *ws.doc();
  if (!ws.add_hand_pose(s.session->pose())) {
    doc.message = "could not add the pose (it does not fit this character)";
    return false;
  }
  const std::shared_ptr<const Rig> rig = ws.rig_ptr();
  const Pose pose = s.session->pose();
  // The edit holds the character it was made on: after another one is opened it no longer applies.
  doc.undo.push({EditKind::kSamplePoses,
                 [&ws, rig] { return ws.rig_ptr() == rig && ws.remove_last_hand_pose(); },
                 [&ws, rig, pose] { return ws.rig_ptr() == rig && ws.add_hand_pose(pose); }});
  doc.message = "added sample pose " + std::to_string(ws.hand_poses().size()) + " (" +
                std::to_string(ws.used_samples().size()) + " sample poses for Reduce)";
  return true;
}

void register_puppet_actions(PuppetPanelState& s, Workspace& ws) {
  ScriptRegistry& r = script_registry();
  const auto pin = [&s](bool on) {
    return [&s, on](const ScriptArgs& a) -> std::string {
      if (!s.session) return "no puppet (reduce first)";
      if (a.size() != 1) return "want an effector name";
      const int e = find_puppet_effector(*s.session, a[0]);
      if (e < 0) return "no effector '" + a[0] + "'";
      s.session->set_pinned(e, on);
      return "";
    };
  };
  r.action("puppet.pin", pin(true));
  r.action("puppet.unpin", pin(false));
  // The document is looked up when the action runs: another character may have been opened since.
  r.action("puppet.time", [&s, &ws](const ScriptArgs& a) -> std::string {
    if (a.size() != 1) return "want seconds";
    if (!ws.doc() || !s.session) return "no puppet (open a character and reduce first)";
    puppet_scrub_to(s, *ws.doc(), std::atof(a[0].c_str()));
    return "";
  });
  r.action("puppet.key", [&s, &ws](const ScriptArgs&) -> std::string {
    if (!ws.doc() || !s.session) return "no puppet (open a character and reduce first)";
    puppet_set_key_now(s, *ws.doc(), ws);
    return ws.doc()->message.rfind("key at", 0) == 0 ? "" : ws.doc()->message;
  });
  r.action("puppet.add_sample", [&s, &ws](const ScriptArgs&) -> std::string {
    if (!ws.doc() || !s.session) return "no puppet (open a character)";
    return puppet_add_sample_pose(s, ws) ? "" : ws.doc()->message;
  });
  r.action("puppet.export", [&ws](const ScriptArgs& a) -> std::string {
    if (!ws.doc()) return "no character open";
    if (a.size() > 1) return "want a path, or none (the document's export path)";
    return puppet_export(ws, a.empty() ? std::string() : a[0]);
  });
}

void publish_puppet(const PuppetPanelState& s, const Document& doc, const PuppetView& v,
                    size_t ws_hand_poses) {
  ScriptRegistry& r = script_registry();
  if (!r.active()) return;
  r.publish("puppet.ready", s.session.has_value());
  r.publish("puppet.sample_poses_by_hand", static_cast<double>(ws_hand_poses));
  r.publish("puppet.error", s.error);
  r.publish("puppet.time", doc.keys.time);
  r.publish("puppet.message", doc.message);
  r.publish("puppet.take_id", static_cast<double>(doc.keys.take_id));
  r.publish("puppet.can_undo", doc.undo.can_undo());
  r.publish("puppet.can_redo", doc.undo.can_redo());
  const Take* t = edited_take(doc);
  std::vector<double> times;
  if (t)
    for (const TakeKey& k : t->keys) times.push_back(k.time);
  r.publish("puppet.take_keys", static_cast<double>(times.size()));
  r.publish("puppet.key_times", std::move(times));
  if (!s.session) return;
  const PuppetSession& ps = *s.session;
  std::vector<double> pose;
  for (const Trs& t : ps.pose().local)
    for (double c : {t.rotation.w(), t.rotation.x(), t.rotation.y(), t.rotation.z()}) pose.push_back(c);
  for (int root : s.built_rig->skeleton.roots())
    for (int k = 0; k < 3; ++k) pose.push_back(ps.pose().local[root].translation[k]);
  r.publish("puppet.rotations", std::vector<double>(pose.begin(), pose.begin() + 4 * ps.pose().local.size()));
  r.publish("puppet.pose", std::move(pose));
  r.publish("puppet.method", std::string(ps.method()));
  r.publish("puppet.effectors", static_cast<double>(ps.effectors().size()));
  r.publish("puppet.pins", static_cast<double>(ps.pins().size()));
  r.publish("puppet.pin_error", ps.pin_error());
  r.publish("puppet.reach_error", s.last_reach_error);
  r.publish("puppet.rotate_degrees", s.last_rotate_degrees);
  r.publish("puppet.reach_unreachable", s.last_reach_unreachable);
  r.publish("puppet.reach_target",
            std::vector<double>{s.reach_target.x(), s.reach_target.y(), s.reach_target.z()});
  r.publish("puppet.rotate_trace", s.rotate_trace);
  r.publish("puppet.diagonal", ps.diagonal());
  r.publish("puppet.by_hand", s.by_hand);
  r.publish("puppet.handles", static_cast<double>(s.bone_end.size()));
  r.publish("puppet.limits", !ps.joint_limits().empty());
  r.publish("puppet.playing", s.playing);
  for (size_t e = 0; e < ps.effectors().size(); ++e) {
    const Eigen::Vector3d p = ps.effector_position(static_cast<int>(e));
    r.publish("puppet.effector." + ps.effectors()[e].name, std::vector<double>{p.x(), p.y(), p.z()});
    r.publish("puppet.chain." + ps.effectors()[e].name,
              static_cast<double>(ps.effectors()[e].chain_bones.size()));
    // A limit reached (what the handle shows), and how far the chain's bones stand outside their limits
    // (radians, largest over the bones and axes; 0 inside, or without limits).
    r.publish("puppet.limit_reached." + ps.effectors()[e].name, ps.limit_reached(static_cast<int>(e)));
    double excess = 0.0;
    if (!ps.joint_limits().empty())
      for (int b : ps.effectors()[e].chain_bones)
        excess = std::max(
            excess,
            puppet_limit_excess(ps.joint_limits(), b, ps.pose().local[b].rotation).lpNorm<Eigen::Infinity>());
    r.publish("puppet.limit_excess." + ps.effectors()[e].name, excess);
    ImVec2 sp;
    if (puppet_project(v, p, sp)) r.point(puppet_effector_point_name(ps.effectors()[e]), {sp.x, sp.y});
  }
  for (size_t d = 0; d < s.handle_names.size(); ++d) {
    ImVec2 sp;
    if (puppet_project(v, puppet_rotate_handle(s, v, static_cast<int>(d)), sp))
      r.point(s.handle_names[d], {sp.x, sp.y});
    if (puppet_project(v, ps.joint_position(ps.retarget().bones[d]), sp))  // the joint it turns about
      r.publish("puppet.joint_px." + s.handle_names[d], std::vector<double>{sp.x, sp.y});
    const Eigen::Quaterniond& q = ps.pose().local[ps.retarget().bones[d]].rotation;
    r.publish("puppet.rotation." + s.handle_names[d], std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  }
  ImVec2 sp;
  if (puppet_project(v, puppet_root_handle(s), sp)) r.point("root", {sp.x, sp.y});
}

}  // namespace

void draw_puppet_panel(PuppetPanelState& s, Workspace& ws, float side_panel_width, float timeline_height,
                       float ui_scale, double dt_seconds) {
  rebuild_puppet_session(s, ws);
  ImGui::TextWrapped(
      "Pose with the mouse: drag an orange handle to turn its bone (Shift: twist), a cyan diamond to reach "
      "with "
      "the end of a chain (right-click: pin it), the white ring to move the character (Shift: turn). K sets "
      "a "
      "key at the cursor; Ctrl+Z / Ctrl+Shift+Z undo and redo.");
  if (!ws.has_character() || !ws.doc()) return;
  Document& doc = *ws.doc();
  if (!s.session && morph_only(ws.rig())) {
    ImGui::TextWrapped(
        "No puppet: this character has only blend shapes (no skin, no bones to pose). Drive "
        "them in the Blend shapes tab.");
    publish_puppet(s, doc, PuppetView{}, ws.hand_poses().size());
    return;
  }
  if (!s.session) {
    ImGui::TextWrapped("%s", s.error.empty() ? "No puppet for this character." : s.error.c_str());
    publish_puppet(s, doc, PuppetView{}, ws.hand_poses().size());
    return;
  }
  PuppetSession& ps = *s.session;
  const PuppetView view = puppet_view(ws, side_panel_width, timeline_height, ui_scale);
  register_puppet_actions(s, ws);

  ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput) {
    // The keys of the one shortcut table (shortcuts.cpp), which Help > Keyboard shortcuts lists.
    if (shortcut_pressed(Shortcut::kRedo, false))
      doc.message = doc.undo.redo();
    else if (shortcut_pressed(Shortcut::kUndo, false))
      doc.message = doc.undo.undo();
    if (shortcut_pressed(Shortcut::kPoseKey, false)) puppet_set_key_now(s, doc, ws);
  }

  if (s.by_hand)
    ImGui::TextWrapped(
        "No device yet: every bone is a handle. Pose the character, press \"Add as sample pose\" for each "
        "pose you want it to make (a few different ones), then Reduce designs a device from them.");
  ImGui::Text("%zu handles, %zu effectors, %zu pinned", s.bone_end.size(), ps.effectors().size(),
              ps.pins().size());
  if (!s.by_hand) {
    const FillWords fill = ps.fill_words();
    ImGui::TextWrapped("%s", fill.text.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Method: %s", fill.method.c_str());
  }
  if (ImGui::Button("Add as sample pose")) puppet_add_sample_pose(s, ws);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Keeps this pose as a sample pose of the project (saved with it); Reduce designs the "
        "device from the sample poses, the ticked clips' and these.");
  ImGui::SameLine();
  ImGui::TextDisabled("%zu posed by hand", ws.hand_poses().size());
  if (ImGui::Button("Undo")) doc.message = doc.undo.undo();
  ImGui::SameLine();
  if (ImGui::Button("Redo")) doc.message = doc.undo.redo();
  ImGui::SameLine();
  if (ImGui::Button("Reset pose")) {
    ps.begin_edit();
    ps.reset();
    if (ps.end_edit()) record_pose_edit(doc, ps);
  }
  if (ImGui::TreeNode("Effectors (tick to pin)")) {
    for (size_t e = 0; e < ps.effectors().size(); ++e) {
      bool pinned = ps.pinned(static_cast<int>(e));
      if (ImGui::Checkbox(ps.effectors()[e].name.c_str(), &pinned)) {
        ps.begin_edit();
        ps.set_pinned(static_cast<int>(e), pinned);
        if (ps.end_edit()) record_pose_edit(doc, ps);
      }
    }
    ImGui::TreePop();
  }
  if (!doc.message.empty()) ImGui::TextWrapped("%s", doc.message.c_str());
  draw_puppet_keyframes(s, doc, ws);

  viewport_puppet_input(s, doc, view, ui_scale);
  // Playback of the take (interpolated as glTF LINEAR/slerp plays it), else the puppet's pose; either way
  // the puppet, not the clip player, poses the character.
  ws.puppet_drives_pose = true;
  ws.playback.playing = false;
  const Take* t = edited_take(doc);
  double& time = doc.keys.time;
  if (s.playing && t && !t->keys.empty()) {
    time += dt_seconds;
    if (time > t->duration()) {
      if (s.loop) {
        time = t->duration() > 0 ? std::fmod(time, t->duration()) : 0.0;
      } else {
        time = t->duration();
        s.playing = false;
      }
    }
    std::vector<Eigen::Quaterniond> rotations;
    std::vector<Eigen::Vector3d> roots;
    Pose p = ps.pose();
    sample_take(*t, time, rotations, roots, &p.weights);
    for (size_t j = 0; j < rotations.size() && j < p.local.size(); ++j) p.local[j].rotation = rotations[j];
    const std::vector<int> rig_roots = ws.rig().skeleton.roots();
    for (size_t r = 0; r < roots.size() && r < rig_roots.size(); ++r)
      p.local[rig_roots[r]].translation = roots[r];
    ws.show_pose(std::move(p));
  } else {
    ws.show_pose(ps.pose());
    draw_puppet_handles(s, view, ui_scale);
  }
  publish_puppet(s, doc, view, ws.hand_poses().size());
}

}  // namespace tangible::app
