// Blend shapes tab: see blend_shapes_panel.h.
#include "app/gui/blend_shapes_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <imgui.h>

#include "app/gui/layout_check.h"
#include "app/gui/live_widgets.h"
#include "app/gui/ui_script.h"
#include "app/part_names.h"

namespace tangible::app {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr MorphAngle kAngles[] = {MorphAngle::kTwist1, MorphAngle::kBendA, MorphAngle::kBendB,
                                  MorphAngle::kTwist2, MorphAngle::kTwist};

std::string channel_label(const Rig& rig, int channel) {
  const std::string name = morph_channel_name(rig.mesh, channel);
  return name.empty() ? "channel " + std::to_string(channel) : name;
}

// "slider 1", "joint Head", "J2 · neck", "free joint 1": how the table names a source.
std::string source_label(const Workspace& ws, const MorphSource& src) {
  const Rig& rig = ws.rig();
  switch (src.kind) {
    case MorphSourceKind::kSlider:
      return "slider " + std::to_string(src.index + 1);
    case MorphSourceKind::kPoseJoint:
      if (src.index < rig.skeleton.joint_count()) return "joint " + rig.skeleton.names[src.index];
      return "joint #" + std::to_string(src.index);
    case MorphSourceKind::kPlanJoint:
      return ws.plan ? part_display_name(*ws.plan, src.index, &rig.skeleton) : "plan part " + std::to_string(src.index);
    case MorphSourceKind::kFreeJoint:
      return "free joint " + std::to_string(src.index + 1);
  }
  return "?";
}

// The joint a proposal reads by default: one named like a head, else the first root.
int default_face_joint(const Skeleton& s) {
  for (const char* want : {"head", "Head", "HEAD", "jaw", "Jaw", "neck", "Neck"})
    for (int j = 0; j < s.joint_count(); ++j)
      if (s.names[j].find(want) != std::string::npos) return j;
  return s.roots().empty() ? 0 : s.roots()[0];
}

// Drops sources no row names (their index stays meaningful: a slider's number is its index field).
void prune_sources(MorphMapping& m) {
  for (int s = static_cast<int>(m.sources.size()) - 1; s >= 0; --s) {
    const bool used = std::any_of(m.rows.begin(), m.rows.end(), [&](const MorphMappingRow& r) { return r.source == s; });
    if (!used) remove_morph_source(m, s);
  }
}

int next_slider_number(const MorphMapping& m) {
  int n = 0;
  for (const MorphSource& s : m.sources)
    if (s.kind == MorphSourceKind::kSlider) n = std::max(n, s.index + 1);
  return n;
}

// A new row: on the first source (a new slider when there is none), on the first channel no row drives.
void add_row(BlendShapeControl& bs, int channels) {
  MorphMapping& m = bs.mapping;
  const int source = m.sources.empty() ? find_or_add_morph_source(m, {MorphSourceKind::kSlider, 0}) : 0;
  int channel = 0;
  for (int c = 0; c < channels; ++c)
    if (std::none_of(m.rows.begin(), m.rows.end(), [&](const MorphMappingRow& r) { return r.channel == c; })) {
      channel = c;
      break;
    }
  m.rows.push_back({source, MorphAngle::kBendA, channel, 0.0, 45.0 / kDegrees});
  bs.mapping_changed();
}

Status propose_for(BlendShapesPanelState& st, Workspace& ws, MorphSource source) {
  const Rig& rig = ws.rig();
  MorphFitJoint fj;  // joint -1: nothing in the pose to fit (a slider): the default layout
  if (source.kind == MorphSourceKind::kPoseJoint) {
    if (source.index < 0 || source.index >= rig.skeleton.joint_count())
      return Error{"no joint " + std::to_string(source.index)};
    fj = morph_fit_joint_of_skeleton(rig.skeleton, source.index);
  } else if (source.kind == MorphSourceKind::kPlanJoint) {
    if (!ws.plan) return Error{"reduce first: there is no plan joint to fit"};
    auto p = morph_fit_joint_of_plan(*ws.plan, source.index);
    if (!p) return Error{p.error()};
    fj = *p;
  }
  if (Status s = ws.blend_shapes.propose(rig, source, fj); !s) return s;
  const MorphFit& fit = *ws.blend_shapes.last_fit();
  char text[200];
  if (fit.fitted)
    std::snprintf(text, sizeof text, "fitted to %d sample poses: RMS error %.3f, largest %.3f (weight units)",
                  fit.sample_count, fit.rms, fit.max_error);
  else
    std::snprintf(text, sizeof text, "%s: the default layout (bend a: V / ^, twist: mouth, bend b)",
                  source.kind == MorphSourceKind::kSlider      ? "a slider has no clip to learn from"
                  : source.kind == MorphSourceKind::kFreeJoint ? "a free joint has no clip to learn from"
                  : fit.sample_count > 0                  ? "the clips keep every blend shape constant"
                                                          : "no clip animates the blend shapes");
  st.message = text;
  return {};
}

void register_actions(BlendShapesPanelState& st, Workspace& ws) {
  ScriptRegistry& r = script_registry();
  BlendShapeControl& bs = ws.blend_shapes;
  r.action("blend.weight", [&bs](const ScriptArgs& a) -> std::string {
    if (a.size() != 2) return "want CHANNEL WEIGHT";
    const int c = std::atoi(a[0].c_str());
    if (c < 0 || c >= bs.channel_count()) return "no channel " + a[0];
    bs.pin(c, static_cast<float>(std::atof(a[1].c_str())));
    return "";
  });
  r.action("blend.release", [&bs](const ScriptArgs& a) -> std::string {
    if (a.empty()) bs.release_all();
    else bs.release(std::atoi(a[0].c_str()));
    return "";
  });
  r.action("blend.slider", [&bs](const ScriptArgs& a) -> std::string {
    if (a.size() != 3) return "want SLIDER ANGLE DEGREES (angle: twist 1, bend a, bend b, twist 2)";
    MorphAngle angle;
    if (!parse_morph_angle(a[1], angle) || angle == MorphAngle::kTwist) return "unknown angle '" + a[1] + "'";
    JointAngles& j = bs.slider(std::max(0, std::atoi(a[0].c_str())));
    const double v = std::atof(a[2].c_str()) / kDegrees;
    (angle == MorphAngle::kTwist1 ? j.twist1 : angle == MorphAngle::kBendA ? j.bend_a
                                              : angle == MorphAngle::kBendB ? j.bend_b : j.twist2) = v;
    return "";
  });
  r.action("blend.add_row", [&bs](const ScriptArgs&) -> std::string {
    if (bs.channel_count() == 0) return "the character has no blend shapes";
    add_row(bs, bs.channel_count());
    return "";
  });
  r.action("blend.remove_row", [&bs](const ScriptArgs& a) -> std::string {
    const int row = a.size() == 1 ? std::atoi(a[0].c_str()) : -1;
    if (row < 0 || row >= static_cast<int>(bs.mapping.rows.size())) return "no row " + (a.empty() ? "" : a[0]);
    bs.mapping.rows.erase(bs.mapping.rows.begin() + row);
    prune_sources(bs.mapping);
    bs.mapping_changed();
    return "";
  });
  r.action("blend.propose", [&st, &ws](const ScriptArgs& a) -> std::string {
    if (a.size() != 2) return "want KIND INDEX (\"pose joint\" 3, \"slider\" 0, \"plan joint\" 2)";
    MorphSource src;
    if (!parse_morph_source_kind(a[0], src.kind)) return "unknown source kind '" + a[0] + "'";
    src.index = std::atoi(a[1].c_str());
    const Status s = propose_for(st, ws, src);
    return s ? "" : s.error();
  });
}

void publish(const BlendShapesPanelState& st, const Workspace& ws) {
  ScriptRegistry& r = script_registry();
  if (!r.active()) return;
  const Rig& rig = ws.rig();
  const BlendShapeControl& bs = ws.blend_shapes;
  r.publish("blend.channels", static_cast<double>(rig.mesh.morph_channel_count()));
  std::string names;
  for (int c = 0; c < rig.mesh.morph_channel_count(); ++c) names += channel_label(rig, c) + "\n";
  r.publish("blend.names", names);
  r.publish("blend.weights", std::vector<double>(bs.shown().begin(), bs.shown().end()));
  r.publish("blend.pinned", static_cast<double>(bs.pinned_count()));
  r.publish("blend.rows", static_cast<double>(bs.mapping.rows.size()));
  r.publish("blend.sources", static_cast<double>(bs.mapping.sources.size()));
  r.publish("blend.free_joints", static_cast<double>(bs.free_joints.size()));  // bound by the Live tab
  std::vector<double> angles;
  for (const JointAngles& a : bs.source_angles())
    for (double v : {a.twist1, a.bend_a, a.bend_b, a.twist2}) angles.push_back(v * kDegrees);
  r.publish("blend.source_angles", angles);
  r.publish("blend.mapping_error", bs.mapping_error());
  r.publish("blend.morph_only", morph_only(rig));
  r.publish("blend.unsaved", bs.unsaved);
  r.publish("blend.message", st.message);
  if (const auto& fit = bs.last_fit()) {
    r.publish("blend.fit_rms", fit->rms);
    r.publish("blend.fit_max", fit->max_error);
    r.publish("blend.fit_samples", static_cast<double>(fit->sample_count));
    r.publish("blend.fit_fitted", fit->fitted);
  }
}

void draw_weights(Workspace& ws) {
  const Rig& rig = ws.rig();
  BlendShapeControl& bs = ws.blend_shapes;
  const int channels = rig.mesh.morph_channel_count();
  text_wrapped_disabled("Drag a slider: the character holds that weight (over clips and the mapping) until "
                        "released.");
  const bool none_held = bs.pinned_count() == 0;  // once: the button changes it
  if (none_held) ImGui::BeginDisabled();
  if (ImGui::SmallButton("Release all")) bs.release_all();
  if (none_held) ImGui::EndDisabled();
  ScriptRegistry& r = script_registry();
  const float release_width = ImGui::CalcTextSize("Release").x + 2 * ImGui::GetStyle().FramePadding.x;
  for (int c = 0; c < channels; ++c) {
    ImGui::PushID(c);
    float w = c < static_cast<int>(bs.shown().size()) ? bs.shown()[c] : 0.0f;
    const bool held = bs.pinned(c);
    const std::string name = channel_label(rig, c);
    ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x * 0.55f));
    if (held) ImGui::PushStyleColor(ImGuiCol_SliderGrab, ImVec4(1.0f, 0.6f, 0.15f, 1.0f));
    if (ImGui::SliderFloat("##weight", &w, 0.0f, 1.0f, "%.2f")) bs.pin(c, w);
    if (held) ImGui::PopStyleColor();
    if (r.active()) {
      const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
      r.point("blend.weight " + std::to_string(c), {0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y)});
      r.publish("blend.weight " + std::to_string(c) + " width", static_cast<double>(hi.x - lo.x));
    }
    ImGui::SameLine();
    // The name, cut to what is left beside the Release button (whole name in the tooltip).
    const float room = ImGui::GetContentRegionAvail().x - (held ? release_width + ImGui::GetStyle().ItemSpacing.x : 0);
    std::string shown = name;
    if (ImGui::CalcTextSize(shown.c_str()).x > room) {
      while (!shown.empty() && ImGui::CalcTextSize((shown + "...").c_str()).x > room) shown.pop_back();
      shown += "...";
    }
    ImGui::TextUnformatted(shown.c_str());
    if (shown != name && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", name.c_str());
    if (held) {
      ImGui::SameLine();
      if (ImGui::SmallButton("Release")) bs.release(c);
    }
    ImGui::PopID();
  }
}

// The source picker of a row: the mapping's sources, then new ones (a new slider, a free joint of the
// device, a plan joint part, a skeleton joint). Returns the source index chosen (adding it), or -1 when unchanged.
int source_combo(Workspace& ws, int current) {
  BlendShapeControl& bs = ws.blend_shapes;
  const Rig& rig = ws.rig();
  int chosen = -1;
  const std::string preview =
      current >= 0 && current < static_cast<int>(bs.mapping.sources.size()) ? source_label(ws, bs.mapping.sources[current]) : "?";
  if (!ImGui::BeginCombo("##source", preview.c_str(), ImGuiComboFlags_HeightLarge | ImGuiComboFlags_NoArrowButton))
    return -1;
  for (int s = 0; s < static_cast<int>(bs.mapping.sources.size()); ++s)
    if (ImGui::Selectable((source_label(ws, bs.mapping.sources[s]) + "##s" + std::to_string(s)).c_str(), s == current))
      chosen = s;
  ImGui::Separator();
  const int slider = next_slider_number(bs.mapping);
  if (ImGui::Selectable(("new: slider " + std::to_string(slider + 1)).c_str()))
    chosen = find_or_add_morph_source(bs.mapping, {MorphSourceKind::kSlider, slider});
  // Joint parts plugged beside the plan's tree (the Live tab binds them; the built-in simulator plugs one).
  for (int f = 0; f < std::max<int>(2, static_cast<int>(bs.free_joints.size()) + 1); ++f)
    if (ImGui::Selectable(("device: free joint " + std::to_string(f + 1) + "##f" + std::to_string(f)).c_str()))
      chosen = find_or_add_morph_source(bs.mapping, {MorphSourceKind::kFreeJoint, f});
  if (ws.plan)
    for (int p = 0; p < static_cast<int>(ws.plan->parts.size()); ++p)
      if (ws.plan->parts[p].kind == PartKind::kJoint &&
          ImGui::Selectable(("plan: " + part_display_name(*ws.plan, p, &rig.skeleton) + "##p" + std::to_string(p)).c_str()))
        chosen = find_or_add_morph_source(bs.mapping, {MorphSourceKind::kPlanJoint, p});
  for (int j = 0; j < rig.skeleton.joint_count(); ++j)
    if (ImGui::Selectable(("joint: " + rig.skeleton.names[j] + "##j" + std::to_string(j)).c_str()))
      chosen = find_or_add_morph_source(bs.mapping, {MorphSourceKind::kPoseJoint, j});
  ImGui::EndCombo();
  return chosen;
}

void draw_mapping(Workspace& ws) {
  const Rig& rig = ws.rig();
  BlendShapeControl& bs = ws.blend_shapes;
  MorphMapping& m = bs.mapping;
  const int channels = rig.mesh.morph_channel_count();
  text_wrapped_disabled("Each row adds (angle - angle at 0) / (angle at 1 - angle at 0) to its blend shape; a "
                        "blend shape's rows add up, clamped to 0..1. Degrees.");
  bool changed = false;
  int remove = -1;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp |
                                ImGuiTableFlags_BordersInnerV;
  if (!m.rows.empty() && ImGui::BeginTable("mapping", 6, flags)) {
    ImGui::TableSetupColumn("source", ImGuiTableColumnFlags_WidthStretch, 1.1f);
    ImGui::TableSetupColumn("angle", ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableSetupColumn("blend shape", ImGuiTableColumnFlags_WidthStretch, 1.5f);
    ImGui::TableSetupColumn("at 0", ImGuiTableColumnFlags_WidthStretch, 0.7f);
    ImGui::TableSetupColumn("at 1", ImGuiTableColumnFlags_WidthStretch, 0.7f);
    ImGui::TableSetupColumn("##remove", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableHeadersRow();
    for (int i = 0; i < static_cast<int>(m.rows.size()); ++i) {
      MorphMappingRow& row = m.rows[i];
      ImGui::PushID(i);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-FLT_MIN);
      if (const int s = source_combo(ws, row.source); s >= 0 && s != row.source) row.source = s, changed = true;
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-FLT_MIN);
      if (ImGui::BeginCombo("##angle", morph_angle_name(row.angle), ImGuiComboFlags_NoArrowButton)) {
        for (MorphAngle a : kAngles)
          if (ImGui::Selectable(morph_angle_name(a), a == row.angle)) row.angle = a, changed = true;
        ImGui::EndCombo();
      }
      if (ImGui::IsItemHovered() && row.angle == MorphAngle::kTwist)
        ImGui::SetTooltip("twist = twist 1 + twist 2 (a pose fixes only their sum)");
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-FLT_MIN);
      if (ImGui::BeginCombo("##channel", channel_label(rig, row.channel).c_str(),
                            ImGuiComboFlags_HeightLarge | ImGuiComboFlags_NoArrowButton)) {
        for (int c = 0; c < channels; ++c)
          if (ImGui::Selectable((channel_label(rig, c) + "##c" + std::to_string(c)).c_str(), c == row.channel))
            row.channel = c, changed = true;
        ImGui::EndCombo();
      }
      for (double* value : {&row.angle_zero, &row.angle_one}) {
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-FLT_MIN);
        float deg = static_cast<float>(*value * kDegrees);
        ImGui::PushID(value == &row.angle_zero ? "zero" : "one");
        if (ImGui::DragFloat("##deg", &deg, 0.5f, -180.0f, 180.0f, "%.0f°")) {
          *value = deg / kDegrees;
          changed = true;
        }
        ImGui::PopID();
      }
      ImGui::TableNextColumn();
      if (ImGui::SmallButton("x")) remove = i;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("remove this row");
      ImGui::PopID();
    }
    layout_check_table("Blend shapes/mapping");
    ImGui::EndTable();
  } else if (m.rows.empty()) {
    text_wrapped_disabled("No rows: nothing drives the blend shapes. Add a row, or Propose from clips below.");
  }
  if (remove >= 0) {
    m.rows.erase(m.rows.begin() + remove);
    changed = true;
  }
  if (ImGui::Button("Add row") && channels > 0) add_row(bs, channels);
  if (changed) {
    prune_sources(m);
    bs.mapping_changed();
  }
  if (!bs.mapping_error().empty()) text_wrapped_coloured(ImVec4(1, 0.4f, 0.3f, 1), bs.mapping_error());

  // The sources' angles now (what the rows read) and the slider sources' own sliders.
  for (int s = 0; s < static_cast<int>(m.sources.size()); ++s) {
    const MorphSource& src = m.sources[s];
    ImGui::PushID(1000 + s);
    if (src.kind == MorphSourceKind::kSlider) {
      ImGui::TextUnformatted(source_label(ws, src).c_str());
      JointAngles& a = bs.slider(src.index);
      const char* names[4] = {"twist 1", "bend a", "bend b", "twist 2"};
      double* values[4] = {&a.twist1, &a.bend_a, &a.bend_b, &a.twist2};
      for (int k = 0; k < 4; ++k) {
        float rad = static_cast<float>(*values[k]);
        ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x * 0.55f));
        if (ImGui::SliderAngle(names[k], &rad, -90.0f, 90.0f, "%.0f°")) *values[k] = rad;
      }
    } else if (s < static_cast<int>(bs.source_angles().size())) {
      const JointAngles& a = bs.source_angles()[s];
      const std::string text = source_label(ws, src);
      ImGui::TextWrapped("%s%s: twist %.0f°, bend a %.0f°, bend b %.0f°", text.c_str(),
                         src.kind == MorphSourceKind::kFreeJoint &&
                                 src.index >= static_cast<int>(bs.free_joints.size())
                             ? " (none bound: plug a joint beside the plan, Live tab)"
                             : "",
                         (a.twist1 + a.twist2) * kDegrees, a.bend_a * kDegrees, a.bend_b * kDegrees);
    }
    ImGui::PopID();
  }
}

void draw_propose(BlendShapesPanelState& st, Workspace& ws) {
  const Rig& rig = ws.rig();
  const Skeleton& sk = rig.skeleton;
  text_wrapped_disabled("Fits the rows of one source to the clips that animate the blend shapes (a least-squares "
                        "fit over their sample poses); without such clips, the paper's layout: bend a gives a V "
                        "(smile) and a ^ (frown), twist opens the mouth.");
  const bool joints = sk.joint_count() > 0 && !morph_only(rig);
  const bool parts = ws.plan.has_value();
  if (!joints && st.propose_kind == 0) st.propose_kind = 2;
  if (joints) {
    ImGui::RadioButton("joint", &st.propose_kind, 0);
    ImGui::SameLine();
  }
  if (parts) {
    ImGui::RadioButton("plan joint", &st.propose_kind, 1);
    ImGui::SameLine();
  }
  if (!parts && st.propose_kind == 1) st.propose_kind = joints ? 0 : 2;
  ImGui::RadioButton("slider", &st.propose_kind, 2);
  MorphSource src;
  if (st.propose_kind == 0) {
    if (st.propose_joint < 0 || st.propose_joint >= sk.joint_count()) st.propose_joint = default_face_joint(sk);
    ImGui::SetNextItemWidth(-FLT_MIN);
    if (ImGui::BeginCombo("##proposejoint", sk.names[st.propose_joint].c_str(), ImGuiComboFlags_HeightLarge)) {
      for (int j = 0; j < sk.joint_count(); ++j)
        if (ImGui::Selectable((sk.names[j] + "##pj" + std::to_string(j)).c_str(), j == st.propose_joint))
          st.propose_joint = j;
      ImGui::EndCombo();
    }
    src = {MorphSourceKind::kPoseJoint, st.propose_joint};
  } else if (st.propose_kind == 1) {
    if (st.propose_part < 0 || st.propose_part >= static_cast<int>(ws.plan->parts.size()) ||
        ws.plan->parts[st.propose_part].kind != PartKind::kJoint)
      st.propose_part = first_joint_part(*ws.plan);
    ImGui::SetNextItemWidth(-FLT_MIN);
    if (ImGui::BeginCombo("##proposepart", part_display_name(*ws.plan, st.propose_part, &sk).c_str())) {
      for (int p = 0; p < static_cast<int>(ws.plan->parts.size()); ++p)
        if (ws.plan->parts[p].kind == PartKind::kJoint &&
            ImGui::Selectable(part_display_name(*ws.plan, p, &sk).c_str(), p == st.propose_part))
          st.propose_part = p;
      ImGui::EndCombo();
    }
    src = {MorphSourceKind::kPlanJoint, st.propose_part};
  } else {
    int n = 0;  // the first slider of the mapping, else slider 1
    for (const MorphSource& s : ws.blend_shapes.mapping.sources)
      if (s.kind == MorphSourceKind::kSlider) {
        n = s.index;
        break;
      }
    src = {MorphSourceKind::kSlider, n};
  }
  if (ImGui::Button("Propose from clips")) {
    if (Status s = propose_for(st, ws, src); !s) st.message = s.error();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Replaces the rows of %s; other rows stay.", source_label(ws, src).c_str());
  if (const auto& fit = ws.blend_shapes.last_fit(); fit && fit->fitted && !fit->channel_rms.empty()) {
    if (ImGui::TreeNode("RMS error per blend shape")) {
      for (int c = 0; c < static_cast<int>(fit->channel_rms.size()); ++c)
        ImGui::Text("%s: %.3f", channel_label(rig, c).c_str(), fit->channel_rms[c]);
      ImGui::TreePop();
    }
  }
}

}  // namespace

bool blend_shapes_tab_wanted(const Workspace& ws) {
  return ws.has_character() && ws.rig().mesh.morph_channel_count() > 0;
}

void draw_blend_shapes_panel(BlendShapesPanelState& st, Workspace& ws) {
  if (!blend_shapes_tab_wanted(ws)) {
    ImGui::TextWrapped("This character has no blend shapes (morph targets).");
    return;
  }
  const Rig& rig = ws.rig();
  if (st.built_rig != &rig) st = BlendShapesPanelState{}, st.built_rig = &rig;
  register_actions(st, ws);
  const int channels = rig.mesh.morph_channel_count();
  ImGui::TextWrapped("%d blend shape%s on %zu mesh%s.", channels, channels == 1 ? "" : "s", rig.mesh.morphs.size(),
                     rig.mesh.morphs.size() == 1 ? "" : "es");
  if (morph_only(rig))
    text_wrapped_coloured(ImVec4(1.0f, 0.8f, 0.35f, 1.0f),
                          "This character has only blend shapes (no skin): there is nothing to reduce. Drive "
                          "them here, with the weight sliders or with sliders mapped to them.");
  if (ImGui::CollapsingHeader("Weights", ImGuiTreeNodeFlags_DefaultOpen)) draw_weights(ws);
  if (ImGui::CollapsingHeader("Mapping", ImGuiTreeNodeFlags_DefaultOpen)) draw_mapping(ws);
  if (ImGui::CollapsingHeader("Proposal", ImGuiTreeNodeFlags_DefaultOpen)) draw_propose(st, ws);
  if (!st.message.empty()) ImGui::TextWrapped("%s", st.message.c_str());
  ImGui::Separator();
  if (ImGui::Button("Save project")) ws.save_project();
  if (ws.blend_shapes.unsaved)
    text_disabled_beside("(mapping not saved)");
  else if (!ws.save_feedback.empty())
    text_disabled_beside(ws.save_feedback);
  publish(st, ws);
}

}  // namespace tangible::app
