#include "app/gui/live_takes.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/gui/document_actions.h"
#include "app/gui/live_widgets.h"
#include "app/gui/shortcuts.h"
#include "app/gui/ui_script.h"
#include "app/live_host.h"
#include "hw/serial_reader.h"
#include "io/gltf_animation_export.h"
#include "io/take_journal.h"

namespace tangible::app {

double device_clock(const LivePanelState& s) { return s.reader ? s.reader->clock() : s.clock; }

// Hands the recorder's pending events to the document's journal (edits outside a live take: keys, renames).
void flush_journal(LivePanelState& s) {
  if (!s.doc) return;
  if (Status st = s.doc->takes.flush(); !st) s.message = st.error();
}

namespace {

// Record take / Key / Stop.
void draw_record_buttons(LivePanelState& s, Workspace& ws) {
  Recorder& rec = *s.recorder();
  const Take* current = rec.recording() ? rec.find_take(rec.current_take()) : nullptr;
  if (rec.recording()) {
    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "REC %.1f s, %zu keys", current ? current->duration() : 0.0,
                       current ? current->keys.size() : size_t(0));
    ImGui::SameLine();
    if (ImGui::Button("Stop")) {
      if (s.session) {
        const Status st = s.session->end_take(s.source == LiveSource::kVirtual ? s.clock : device_clock(s));
        if (!st) s.message = st.error();
      } else {
        rec.end_take();
      }
      flush_journal(s);
    }
    return;
  }
  const std::string why = record_blocked_reason(s, ws);
  if (!why.empty()) ImGui::BeginDisabled();
  if (ImGui::Button("Record take")) {
    const bool virtual_device = s.source == LiveSource::kVirtual;
    s.take_start = virtual_device ? s.clock : device_clock(s);
    auto id = s.session->begin_take("", s.take_start, virtual_device);
    if (id.ok())
      s.selected_take = *id, s.playing = false;
    else
      s.message = id.error();
  }
  ImGui::SameLine();
  if (ImGui::Button("Key (K)") ||
      (why.empty() && shortcut_pressed(Shortcut::kLiveKey, false) && !ImGui::GetIO().WantTextInput)) {
    const Take* sel = rec.find_take(s.selected_take);
    // Keys go into the selected keyframe take, or a new one.
    if (!sel || sel->mode != TakeMode::kKeyframe) {
      auto id = rec.begin_take("", TakeMode::kKeyframe);
      if (id.ok()) s.selected_take = *id, s.keyframe_cursor = 0;
      rec.end_take();
    }
    const LivePose& live = s.session->live();
    TakeKey key;
    key.time = s.keyframe_cursor;
    key.rotations.resize(rec.joint_count());
    for (int j = 0; j < rec.joint_count(); ++j) key.rotations[j] = live.pose().local[j].rotation;
    for (int r : live.roots()) key.root_translations.push_back(live.pose().local[r].translation);
    if (rec.morph_count() > 0 && static_cast<int>(ws.blend_shapes.shown().size()) == rec.morph_count())
      key.weights = ws.blend_shapes.shown();  // the face on screen
    const Status st = rec.insert_key(s.selected_take, std::move(key));
    char text[64];
    std::snprintf(text, sizeof text, "key at %.2f s", s.keyframe_cursor);
    s.message = st ? text : st.error();
    if (st) s.keyframe_cursor += s.keyframe_step;
    flush_journal(s);
  }
  if (!why.empty()) {
    ImGui::EndDisabled();
    // Never greyed out silently: the reason beside the buttons (a running script reads it).
    text_disabled_beside("(" + why + ")");
    if (ScriptRegistry& r = script_registry(); r.active()) r.publish("live.record_why", why);
  }
}

// Play / Pause, then the take's time slider (the rest of the line) with its gaps drawn over it in red.
void draw_take_timeline(LivePanelState& s, const Take& take) {
  if (ImGui::Button(s.playing ? "Pause##take" : "Play##take")) s.playing = !s.playing;
  ImGui::SameLine();
  float t = (float)s.play_time;
  const float duration = (float)std::max(take.duration(), 0.01);
  ImGui::SetNextItemWidth(std::max(
      ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("time").x - ImGui::GetStyle().ItemInnerSpacing.x,
      ImGui::GetFontSize() * 4.0f));
  if (ImGui::SliderFloat("time", &t, 0.0f, duration, "%.2f s")) {
    s.play_time = t;
    s.playing = false;
  }
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  const float width = ImGui::CalcItemWidth();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (const TakeGap& g : take.gaps) {
    const float a = lo.x + width * std::clamp((float)g.start / duration, 0.0f, 1.0f);
    const float b = lo.x + width * std::clamp((float)g.end / duration, 0.0f, 1.0f);
    draw->AddRectFilled(ImVec2(a, hi.y - 4), ImVec2(std::max(b, a + 2), hi.y), IM_COL32(230, 60, 50, 255));
  }
  if (!take.gaps.empty()) {
    text_wrapped_coloured(ImVec4(1, 0.5f, 0.4f, 1), std::to_string(take.gaps.size()) +
                                                        " gap(s) without device samples longer than 100 ms");
    if (ImGui::IsItemHovered()) {
      std::string tip;
      for (const TakeGap& g : take.gaps) {
        char line[96];
        std::snprintf(line, sizeof line, "%.2f-%.2f s:", g.start, g.end);
        tip += line;
        for (const std::string& p : g.parts) tip += " " + p;
        tip += "\n";
      }
      ImGui::SetTooltip("%s", tip.c_str());
    }
  }
}

void draw_take_list(LivePanelState& s) {
  Recorder& rec = *s.recorder();
  ImGui::TextUnformatted("Takes");
  for (const Take& t : rec.takes()) {
    char label[200];
    std::snprintf(label, sizeof label, "%s  (%s, %zu keys, %.1f s)##%d", t.name.c_str(),
                  t.mode == TakeMode::kKeyframe ? "keys" : "continuous", t.keys.size(), t.duration(), t.id);
    if (ImGui::Selectable(label, t.id == s.selected_take)) s.selected_take = t.id;
  }
  const Take* sel = rec.find_take(s.selected_take);
  if (!sel || rec.recording()) return;
  if (s.rename_for != sel->id) {  // a take just selected or recorded: its name in the field
    s.rename_for = sel->id;
    std::snprintf(s.rename_buffer, sizeof s.rename_buffer, "%s", sel->name.c_str());
  }
  const ImGuiStyle& style = ImGui::GetStyle();  // the field, its label and Rename on one line
  ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("name").x -
                                       ImGui::CalcTextSize("Rename").x - 2 * style.FramePadding.x -
                                       style.ItemInnerSpacing.x - style.ItemSpacing.x,
                                   ImGui::GetFontSize() * 4.0f));
  ImGui::InputText("name", s.rename_buffer, sizeof s.rename_buffer);
  ImGui::SameLine();
  if (ImGui::Button("Rename")) {
    const Status st = rec.rename_take(sel->id, s.rename_buffer);
    s.message = st ? "renamed" : st.error();
  }
  draw_take_timeline(s, *sel);
  // Nearest key to the cursor, for deletion.
  int nearest = -1;
  double best = 1e9;
  for (int k = 0; k < (int)sel->keys.size(); ++k)
    if (std::abs(sel->keys[k].time - s.play_time) < best)
      best = std::abs(sel->keys[k].time - s.play_time), nearest = k;
  if (nearest >= 0) {
    ImGui::Text("nearest key %d at %.2f s", nearest, sel->keys[nearest].time);
    ImGui::SameLine();
    if (ImGui::Button("Delete key")) {
      const Status st = rec.delete_key(sel->id, nearest);
      s.message = st ? "key deleted" : st.error();
    }
  }
  if (ImGui::Button("Delete take")) {
    if (const Status st = rec.delete_take(sel->id); !st) s.message = st.error();
    s.selected_take = -1;
  }
}

void draw_export(LivePanelState& s, Workspace& ws) {
  ImGui::Separator();
  Document& doc = *s.doc;
  std::snprintf(s.export_path, sizeof s.export_path, "%s", doc.export_path.c_str());
  if (ImGui::InputText("export to", s.export_path, sizeof s.export_path)) doc.export_path = s.export_path;
  item_tooltip(s.export_path);  // the whole path: the field shows its start only
  ImGui::SliderFloat("key reduction", &doc.export_tolerance_degrees, 0.0f, 2.0f,
                     doc.export_tolerance_degrees > 0 ? "%.2f deg" : "off: every key");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Keys that linear interpolation between the kept keys reproduces within this many degrees are\n"
        "dropped (default %.2f: the driven bones stay within 0.5 degrees of the plan). 0 keeps every key.",
        kDefaultKeyToleranceDegrees);
  if (ImGui::Button("Export takes as glTF")) {
    s.message = export_document(ws);  // File > Export
  }
}

}  // namespace

void draw_takes(LivePanelState& s, Workspace& ws) {
  draw_record_buttons(s, ws);
  draw_take_list(s);
  draw_export(s, ws);
  flush_journal(s);
}

}  // namespace tangible::app
