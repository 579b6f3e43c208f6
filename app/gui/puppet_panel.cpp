// Pose tab (see puppet_panel.h): handles over the 3D view, the drags, undo/redo, keys and the timeline.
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

#include "app/gui/live_panel.h"
#include "app/gui/ui_script.h"
#include "core/rig/transform.h"
#include "io/gltf_animation_export.h"

namespace tangible::app {

namespace {

// The 3D view's rectangle (ImGui points) and its projection.
struct PuppetView {
  float x0 = 0, y0 = 0, w = 1, h = 1;
  glm::mat4 pv{1.0f}, inverse{1.0f};
};

PuppetView puppet_view(const Workspace& ws, float side_panel_width, float timeline_height, float ui_scale) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  PuppetView v;
  v.x0 = vp->Pos.x + side_panel_width * ui_scale;
  v.y0 = vp->WorkPos.y;
  v.w = std::max(vp->Pos.x + vp->Size.x - v.x0, 1.0f);
  v.h = std::max(vp->Pos.y + vp->Size.y - timeline_height * ui_scale - v.y0, 1.0f);
  v.pv = ws.camera.projection(v.w / v.h) * ws.camera.view();
  v.inverse = glm::inverse(v.pv);
  return v;
}

// World point -> view point (ImGui points) and NDC depth; false behind the camera.
bool puppet_project(const PuppetView& v, const Eigen::Vector3d& p, ImVec2& out, float* depth = nullptr) {
  const glm::vec4 c =
      v.pv * glm::vec4(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 1.0f);
  if (c.w <= 1e-6f) return false;
  const glm::vec3 ndc = glm::vec3(c) / c.w;
  out = ImVec2(v.x0 + (ndc.x + 1.0f) * 0.5f * v.w, v.y0 + (1.0f - ndc.y) * 0.5f * v.h);
  if (depth) *depth = ndc.z;
  return true;
}

// View point at NDC depth -> world point (the plane through the grabbed point, facing the camera).
Eigen::Vector3d puppet_unproject(const PuppetView& v, float x, float y, float depth) {
  const glm::vec4 ndc((x - v.x0) / v.w * 2.0f - 1.0f, 1.0f - (y - v.y0) / v.h * 2.0f, depth, 1.0f);
  const glm::vec4 w = v.inverse * ndc;
  return Eigen::Vector3d(w.x / w.w, w.y / w.w, w.z / w.w);
}

void rebuild_puppet_session(PuppetPanelState& s, Workspace& ws) {
  const Rig* rig = ws.has_character() ? &ws.rig() : nullptr;
  const Plan* plan = ws.plan ? &*ws.plan : nullptr;
  const size_t parts = plan ? plan->parts.size() : 0;
  if (rig == s.built_rig && plan == s.built_plan && parts == s.built_plan_parts) return;
  s.built_rig = rig;
  s.built_plan = plan;
  s.built_plan_parts = parts;
  s.session.reset();
  s.error.clear();
  s.drag = PuppetPanelState::Drag::kNone;
  s.undo_kinds.clear();
  s.redo_kinds.clear();
  s.key_undo.clear();
  s.key_redo.clear();
  s.take_id = -1;
  s.selected_key = -1;
  if (!rig || !plan) return;
  auto made = PuppetSession::create(*rig, *plan);
  if (!made) {
    s.error = made.error();
    return;
  }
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
  if (s.export_path[0] == 0) {
    std::filesystem::path p = rig->source_path.empty() ? std::filesystem::path("character.glb")
                                                       : std::filesystem::path(rig->source_path);
    p.replace_filename(p.stem().string() + "-posed.glb");
    std::snprintf(s.export_path, sizeof s.export_path, "%s", p.string().c_str());
  }
}

Eigen::Vector3d puppet_rotate_handle(const PuppetPanelState& s, int d) {
  const PuppetSession& ps = *s.session;
  const Eigen::Vector3d o = ps.joint_position(ps.retarget().bones[d]);
  if (s.bone_end[d] < 0) return o;
  return 0.5 * (o + ps.joint_position(s.bone_end[d]));
}

Eigen::Vector3d puppet_root_handle(const PuppetPanelState& s) {
  const PuppetSession& ps = *s.session;
  const std::vector<int> roots = ps.pose().local.empty() ? std::vector<int>{} : s.built_rig->skeleton.roots();
  Eigen::Vector3d p = roots.empty() ? Eigen::Vector3d::Zero() : ps.joint_position(roots[0]);
  p.y() = s.ground_y + ps.placement().translation.y();
  return p;
}

std::string puppet_effector_point_name(const PuppetEffector& e) { return "tip " + e.name; }

int find_puppet_effector(const PuppetSession& ps, const std::string& name) {
  for (size_t e = 0; e < ps.effectors().size(); ++e)
    if (ps.effectors()[e].name == name || puppet_effector_point_name(ps.effectors()[e]) == name)
      return static_cast<int>(e);
  return -1;
}

Recorder* puppet_recorder(LivePanelState& live) { return live.recorder.get(); }

// Key edits: remember the take's keys before, for undo.
void puppet_remember_keys(PuppetPanelState& s, const Take& take) {
  s.key_undo.push_back({take.id, take.keys});
  s.undo_kinds.push_back('k');
  s.redo_kinds.clear();
  s.key_redo.clear();
}

void puppet_restore_keys(Recorder& rec, int take_id, const std::vector<TakeKey>& keys) {
  const Take* t = rec.find_take(take_id);
  if (!t) return;
  for (int k = static_cast<int>(t->keys.size()) - 1; k >= 0; --k) (void)rec.delete_key(take_id, k);
  for (const TakeKey& key : keys) (void)rec.insert_key(take_id, key);
}

void puppet_undo(PuppetPanelState& s, LivePanelState& live, bool redo) {
  std::vector<char>& from = redo ? s.redo_kinds : s.undo_kinds;
  std::vector<char>& to = redo ? s.undo_kinds : s.redo_kinds;
  if (from.empty() || !s.session) return;
  const char kind = from.back();
  from.pop_back();
  if (kind == 'p') {
    if (redo ? s.session->redo() : s.session->undo()) to.push_back('p');
    s.message = redo ? "redo (pose)" : "undo (pose)";
    return;
  }
  std::vector<PuppetPanelState::KeyEdit>& edits = redo ? s.key_redo : s.key_undo;
  std::vector<PuppetPanelState::KeyEdit>& other = redo ? s.key_undo : s.key_redo;
  Recorder* rec = puppet_recorder(live);
  if (edits.empty() || !rec) return;
  PuppetPanelState::KeyEdit e = std::move(edits.back());
  edits.pop_back();
  if (const Take* t = rec->find_take(e.take_id)) other.push_back({e.take_id, t->keys});
  puppet_restore_keys(*rec, e.take_id, e.keys);
  to.push_back('k');
  s.selected_key = -1;
  s.message = redo ? "redo (keys)" : "undo (keys)";
}

// The keyframe take being edited, made on first use. nullptr (and a message) when the recorder is busy.
const Take* puppet_edited_take(PuppetPanelState& s, LivePanelState& live, bool create) {
  Recorder* rec = puppet_recorder(live);
  if (!rec) return nullptr;
  const Take* t = rec->find_take(s.take_id);
  if (t && t->mode == TakeMode::kKeyframe) return t;
  if (!create) return nullptr;
  if (rec->recording()) {
    s.message = "a take is being recorded (Live tab): stop it first";
    return nullptr;
  }
  auto id = rec->begin_take("pose", TakeMode::kKeyframe);
  if (!id) {
    s.message = id.error();
    return nullptr;
  }
  rec->end_take();
  s.take_id = *id;
  return rec->find_take(s.take_id);
}

void puppet_set_key_now(PuppetPanelState& s, LivePanelState& live, const Workspace& ws) {
  const Take* t = puppet_edited_take(s, live, true);
  if (!t || !s.session) return;
  puppet_remember_keys(s, *t);
  TakeKey key = s.session->key(s.time);
  // The face on screen (the Blend shapes panel's sliders and mapping), when the character has one.
  if (const int m = puppet_recorder(live)->morph_count();
      m > 0 && static_cast<int>(ws.blend_shapes.shown().size()) == m)
    key.weights = ws.blend_shapes.shown();
  const Status st = puppet_recorder(live)->insert_key(s.take_id, std::move(key));
  char buf[96];
  std::snprintf(buf, sizeof buf, "key at %.2f s", s.time);
  s.message = st ? buf : st.error();
  if (st) s.time += s.key_step;
}

// Shows the take at the cursor (scrub): the puppet continues from the interpolated pose.
void puppet_scrub_to(PuppetPanelState& s, LivePanelState& live, double time) {
  s.time = std::max(time, 0.0);
  const Take* t = puppet_edited_take(s, live, false);
  if (!t || t->keys.empty() || !s.session) return;
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> roots;
  sample_take(*t, s.time, rotations, roots);
  s.session->set_key_pose(rotations, roots);
}

std::string puppet_export_take(PuppetPanelState& s, LivePanelState& live, Workspace& ws,
                               const std::string& path) {
  const Take* t = puppet_edited_take(s, live, false);
  if (!t || t->keys.empty()) return "no keys to export";
  auto r = io::export_gltf_with_takes(ws.rig(), {*t}, path);
  if (!r) return r.error();
  s.message = "exported " + path;
  return "";
}

void register_puppet_actions(PuppetPanelState& s, LivePanelState& live, Workspace& ws) {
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
  r.action("puppet.time", [&s, &live](const ScriptArgs& a) -> std::string {
    if (a.size() != 1) return "want seconds";
    puppet_scrub_to(s, live, std::atof(a[0].c_str()));
    return "";
  });
  r.action("puppet.key", [&s, &live, &ws](const ScriptArgs&) -> std::string {
    puppet_set_key_now(s, live, ws);
    return s.message.rfind("key at", 0) == 0 ? "" : s.message;
  });
  r.action("puppet.export", [&s, &live, &ws](const ScriptArgs& a) -> std::string {
    if (a.size() != 1) return "want a path";
    return puppet_export_take(s, live, ws, a[0]);
  });
}

void publish_puppet(const PuppetPanelState& s, LivePanelState& live, const PuppetView& v) {
  ScriptRegistry& r = script_registry();
  if (!r.active()) return;
  r.publish("puppet.ready", s.session.has_value());
  r.publish("puppet.error", s.error);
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
  r.publish("puppet.can_undo", !s.undo_kinds.empty());
  r.publish("puppet.can_redo", !s.redo_kinds.empty());
  r.publish("puppet.time", s.time);
  r.publish("puppet.playing", s.playing);
  r.publish("puppet.take_id", static_cast<double>(s.take_id));
  const Recorder* rec = live.recorder.get();
  const Take* t = rec ? rec->find_take(s.take_id) : nullptr;
  std::vector<double> times;
  if (t)
    for (const TakeKey& k : t->keys) times.push_back(k.time);
  r.publish("puppet.take_keys", static_cast<double>(times.size()));
  r.publish("puppet.key_times", std::move(times));
  for (size_t e = 0; e < ps.effectors().size(); ++e) {
    const Eigen::Vector3d p = ps.effector_position(static_cast<int>(e));
    r.publish("puppet.effector." + ps.effectors()[e].name, std::vector<double>{p.x(), p.y(), p.z()});
    r.publish("puppet.chain." + ps.effectors()[e].name,
              static_cast<double>(ps.effectors()[e].chain_bones.size()));
    ImVec2 sp;
    if (puppet_project(v, p, sp)) r.point(puppet_effector_point_name(ps.effectors()[e]), {sp.x, sp.y});
  }
  for (size_t d = 0; d < s.handle_names.size(); ++d) {
    ImVec2 sp;
    if (puppet_project(v, puppet_rotate_handle(s, static_cast<int>(d)), sp))
      r.point(s.handle_names[d], {sp.x, sp.y});
    const Eigen::Quaterniond& q = ps.pose().local[ps.retarget().bones[d]].rotation;
    r.publish("puppet.rotation." + s.handle_names[d], std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  }
  ImVec2 sp;
  if (puppet_project(v, puppet_root_handle(s), sp)) r.point("root", {sp.x, sp.y});
}

// The handle under the mouse: kind 2 effector, 1 rotate, 3 root (in that priority), or 0.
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
    consider(1, static_cast<int>(d), puppet_rotate_handle(s, static_cast<int>(d)), 0.0f);
  consider(3, 0, puppet_root_handle(s), 0.0f);
}

void viewport_puppet_input(PuppetPanelState& s, LivePanelState& live, const PuppetView& v, float ui_scale) {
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
      if (ps.end_edit()) {
        s.undo_kinds.push_back('p');
        s.redo_kinds.clear();
      }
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
      const IkResult r = ps.reach(s.drag_index, target);
      s.last_reach_error = (ps.effector_position(s.drag_index) - target).norm() / ps.diagonal();
      (void)r;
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
    if (ps.end_edit()) {
      s.undo_kinds.push_back('p');
      s.redo_kinds.clear();
      s.key_redo.clear();
    }
    s.drag = Drag::kNone;
  }
  (void)live;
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
        !puppet_project(v, puppet_rotate_handle(s, static_cast<int>(d)), h))
      continue;
    const bool a = active(1, static_cast<int>(d));
    dl->AddLine(o, h, IM_COL32(255, 150, 40, 160), 1.5f * ui_scale);
    dl->AddCircleFilled(h, a ? 1.4f * r : r, a ? IM_COL32(255, 220, 120, 255) : IM_COL32(255, 140, 30, 230),
                        16);
    dl->AddCircle(h, a ? 1.4f * r : r, IM_COL32(40, 20, 0, 255), 16, 1.0f * ui_scale);
    if (a) dl->AddText(ImVec2(h.x + 2 * r, h.y - r), IM_COL32_WHITE, s.handle_names[d].c_str());
  }
  for (size_t e = 0; e < ps.effectors().size(); ++e) {
    ImVec2 c;
    if (!puppet_project(v, ps.effector_position(static_cast<int>(e)), c)) continue;
    const bool pinned = ps.pinned(static_cast<int>(e));
    const bool a = active(2, static_cast<int>(e));
    const float k = a ? 1.5f * r : 1.1f * r;
    const ImVec2 q[4] = {{c.x, c.y - k}, {c.x + k, c.y}, {c.x, c.y + k}, {c.x - k, c.y}};
    dl->AddConvexPolyFilled(q, 4, pinned ? IM_COL32(230, 40, 40, 240) : IM_COL32(40, 210, 230, 230));
    dl->AddPolyline(q, 4, IM_COL32(0, 0, 0, 255), ImDrawFlags_Closed, 1.0f * ui_scale);
    if (a || pinned) {
      const std::string label = ps.effectors()[e].name + (pinned ? " (pinned)" : "");
      dl->AddText(ImVec2(c.x + 2 * r, c.y - r), IM_COL32_WHITE, label.c_str());
    }
  }
  if (s.drag == Drag::kReach) {
    ImVec2 t;
    if (puppet_project(v, s.reach_target, t))
      dl->AddCircle(t, 0.7f * r, IM_COL32(255, 255, 255, 255), 12, 1.5f * ui_scale);
  }
}

void draw_puppet_keyframes(PuppetPanelState& s, LivePanelState& live, Workspace& ws) {
  Recorder* rec = puppet_recorder(live);
  ImGui::Separator();
  ImGui::TextUnformatted("Keyframes");
  if (!rec) {
    ImGui::TextDisabled("(no recorder: open a character)");
    return;
  }
  const Take* t = puppet_edited_take(s, live, false);
  const double duration = t ? t->duration() : 0.0;
  float time = static_cast<float>(s.time);
  ImGui::SetNextItemWidth(-80);
  if (ImGui::SliderFloat("time##puppet", &time, 0.0f,
                         static_cast<float>(std::max(duration + s.key_step, 1.0)), "%.2f s"))
    puppet_scrub_to(s, live, time);
  if (ImGui::Button("Key (K)")) puppet_set_key_now(s, live, ws);
  ImGui::SameLine();
  if (!t || t->keys.empty()) ImGui::BeginDisabled();
  if (ImGui::Button(s.playing ? "Stop##puppet" : "Play##puppet")) {
    s.playing = !s.playing;
    if (!s.playing) puppet_scrub_to(s, live, s.time);
  }
  ImGui::SameLine();
  ImGui::Checkbox("Loop##puppet", &s.loop);
  if (!t || t->keys.empty()) ImGui::EndDisabled();
  ImGui::SameLine();
  float step = static_cast<float>(s.key_step);
  ImGui::SetNextItemWidth(70);
  if (ImGui::DragFloat("step##puppet", &step, 0.05f, 0.05f, 10.0f, "%.2f s")) s.key_step = step;

  if (t) {
    ImGui::Text("Take \"%s\": %zu keys, %.2f s", t->name.c_str(), t->keys.size(), duration);
    // Key ticks on a strip.
    const ImVec2 a = ImGui::GetCursorScreenPos();
    const float width = ImGui::GetContentRegionAvail().x, height = ImGui::GetTextLineHeight();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(a, ImVec2(a.x + width, a.y + height), IM_COL32(50, 50, 55, 255));
    const double span = std::max(duration, 1e-6) * 1.05 + 1e-6;
    for (size_t k = 0; k < t->keys.size(); ++k) {
      const float x = a.x + static_cast<float>(t->keys[k].time / span) * width;
      dl->AddRectFilled(
          ImVec2(x - 2, a.y), ImVec2(x + 2, a.y + height),
          static_cast<int>(k) == s.selected_key ? IM_COL32(255, 220, 80, 255) : IM_COL32(200, 200, 200, 255));
    }
    const float cx = a.x + static_cast<float>(s.time / span) * width;
    dl->AddLine(ImVec2(cx, a.y), ImVec2(cx, a.y + height), IM_COL32(255, 80, 80, 255), 2.0f);
    ImGui::Dummy(ImVec2(width, height));
    for (size_t k = 0; k < t->keys.size(); ++k) {
      char label[64];
      std::snprintf(label, sizeof label, "key %zu at %.2f s##puppetkey%zu", k + 1, t->keys[k].time, k);
      if (ImGui::Selectable(label, static_cast<int>(k) == s.selected_key)) {
        s.selected_key = static_cast<int>(k);
        s.move_to = static_cast<float>(t->keys[k].time);
        puppet_scrub_to(s, live, t->keys[k].time);
      }
    }
    const bool has_key = s.selected_key >= 0 && s.selected_key < static_cast<int>(t->keys.size());
    if (!has_key) ImGui::BeginDisabled();
    if (ImGui::Button("Delete key")) {
      puppet_remember_keys(s, *t);
      (void)rec->delete_key(s.take_id, s.selected_key);
      s.selected_key = -1;
    }
    ImGui::SameLine();
    if (ImGui::Button("Copy key to cursor") && has_key) {
      TakeKey k = t->keys[static_cast<size_t>(s.selected_key)];
      k.time = s.time;
      puppet_remember_keys(s, *t);
      (void)rec->insert_key(s.take_id, std::move(k));
    }
    ImGui::SetNextItemWidth(90);
    ImGui::DragFloat("##moveto", &s.move_to, 0.01f, 0.0f, 1000.0f, "%.2f s");
    ImGui::SameLine();
    if (ImGui::Button("Move key") && has_key && s.move_to >= 0.0f) {
      const Take* tt = rec->find_take(s.take_id);
      TakeKey k = tt->keys[static_cast<size_t>(s.selected_key)];
      puppet_remember_keys(s, *tt);
      (void)rec->delete_key(s.take_id, s.selected_key);
      k.time = s.move_to;
      (void)rec->insert_key(s.take_id, std::move(k));
      s.selected_key = -1;
    }
    if (!has_key) ImGui::EndDisabled();
    ImGui::SetNextItemWidth(-90);
    ImGui::InputText("##puppetexport", s.export_path, sizeof s.export_path);
    ImGui::SameLine();
    if (ImGui::Button("Export take")) {
      const std::string err = puppet_export_take(s, live, ws, s.export_path);
      if (!err.empty()) s.message = err;
    }
  } else {
    ImGui::TextDisabled("No keys yet: pose the character, then Key (K).");
  }
}

}  // namespace

void draw_puppet_panel(PuppetPanelState& s, LivePanelState& live, Workspace& ws, float side_panel_width,
                       float timeline_height, float ui_scale, double dt_seconds) {
  rebuild_puppet_session(s, ws);
  ImGui::TextWrapped(
      "Pose with the mouse: drag an orange handle to turn its bone (Shift: twist), a cyan diamond to reach "
      "with "
      "the end of a chain (right-click: pin it), the white ring to move the character (Shift: turn). K sets "
      "a "
      "key at the cursor; Ctrl+Z / Ctrl+Shift+Z undo and redo.");
  if (!ws.has_character()) return;
  if (!s.session && morph_only(ws.rig())) {
    ImGui::TextWrapped("No puppet: this character has only blend shapes (no skin, no bones to pose). Drive "
                       "them in the Blend shapes tab.");
    publish_puppet(s, live, PuppetView{});
    return;
  }
  if (!s.session) {
    ImGui::TextWrapped("%s", s.error.empty()
                                 ? "Reduce first (Reduce tab): the puppet's handles are the device's joints."
                                 : s.error.c_str());
    publish_puppet(s, live, PuppetView{});
    return;
  }
  PuppetSession& ps = *s.session;
  const PuppetView view = puppet_view(ws, side_panel_width, timeline_height, ui_scale);
  register_puppet_actions(s, live, ws);

  ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput) {
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) puppet_undo(s, live, io.KeyShift);
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) puppet_undo(s, live, true);
    if (!io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_K, false)) puppet_set_key_now(s, live, ws);
  }

  ImGui::Text("%zu handles, %zu effectors, %zu pinned", s.bone_end.size(), ps.effectors().size(),
              ps.pins().size());
  ImGui::TextWrapped("Bones without a joint: %s", ps.fill_description().c_str());
  if (ImGui::Button("Undo")) puppet_undo(s, live, false);
  ImGui::SameLine();
  if (ImGui::Button("Redo")) puppet_undo(s, live, true);
  ImGui::SameLine();
  if (ImGui::Button("Reset pose")) {
    ps.begin_edit();
    ps.reset();
    if (ps.end_edit()) s.undo_kinds.push_back('p'), s.redo_kinds.clear();
  }
  if (ImGui::TreeNode("Effectors (tick to pin)")) {
    for (size_t e = 0; e < ps.effectors().size(); ++e) {
      bool pinned = ps.pinned(static_cast<int>(e));
      if (ImGui::Checkbox(ps.effectors()[e].name.c_str(), &pinned)) {
        ps.begin_edit();
        ps.set_pinned(static_cast<int>(e), pinned);
        if (ps.end_edit()) s.undo_kinds.push_back('p'), s.redo_kinds.clear();
      }
    }
    ImGui::TreePop();
  }
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
  draw_puppet_keyframes(s, live, ws);

  viewport_puppet_input(s, live, view, ui_scale);
  // Playback of the take (interpolated as glTF LINEAR/slerp plays it), else the puppet's pose; either way
  // the puppet, not the clip player, poses the character.
  ws.puppet_drives_pose = true;
  ws.playback.playing = false;
  const Take* t = puppet_edited_take(s, live, false);
  if (s.playing && t && !t->keys.empty()) {
    s.time += dt_seconds;
    if (s.time > t->duration()) {
      if (s.loop) {
        s.time = t->duration() > 0 ? std::fmod(s.time, t->duration()) : 0.0;
      } else {
        s.time = t->duration();
        s.playing = false;
      }
    }
    std::vector<Eigen::Quaterniond> rotations;
    std::vector<Eigen::Vector3d> roots;
    Pose p = ps.pose();
    sample_take(*t, s.time, rotations, roots, &p.weights);
    for (size_t j = 0; j < rotations.size() && j < p.local.size(); ++j) p.local[j].rotation = rotations[j];
    const std::vector<int> rig_roots = ws.rig().skeleton.roots();
    for (size_t r = 0; r < roots.size() && r < rig_roots.size(); ++r)
      p.local[rig_roots[r]].translation = roots[r];
    ws.show_pose(std::move(p));
  } else {
    ws.show_pose(ps.pose());
    draw_puppet_handles(s, view, ui_scale);
  }
  publish_puppet(s, live, view);
}

}  // namespace tangible::app
