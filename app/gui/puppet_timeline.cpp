// The Pose tab's keyframe timeline (puppet_panel_parts.h): the cursor, Key, Play, the key strip and list,
// and the export button (File > Export). Key edits are the model's actions (app/model/key_edits.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>

#include "app/gui/document_actions.h"
#include "app/gui/puppet_panel_parts.h"
#include "app/model/key_edits.h"

namespace tangible::app {

void puppet_set_key_now(PuppetPanelState& s, Document& doc, const Workspace& ws) {
  if (!s.session) return;
  TakeKey key = s.session->key(doc.keys.time);
  if (const int m = doc.takes.recorder().morph_count();
      m > 0 && static_cast<int>(ws.blend_shapes.shown().size()) == m)
    key.weights = ws.blend_shapes.shown();
  doc.message = outcome_line(set_key_at_cursor(doc, std::move(key)));
}

void puppet_scrub_to(PuppetPanelState& s, Document& doc, double time) {
  doc.keys.time = std::max(time, 0.0);
  const Take* t = edited_take(doc);
  if (!t || t->keys.empty() || !s.session) return;
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> roots;
  sample_take(*t, doc.keys.time, rotations, roots);
  s.session->set_key_pose(rotations, roots);
}

namespace {

// The key ticks of `t` on a strip, the cursor in red.
void draw_puppet_key_strip(const Take& t, const Document& doc) {
  const ImVec2 a = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x, height = ImGui::GetTextLineHeight();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(a, ImVec2(a.x + width, a.y + height), IM_COL32(50, 50, 55, 255));
  const double span = std::max(t.duration(), 1e-6) * 1.05 + 1e-6;
  for (size_t k = 0; k < t.keys.size(); ++k) {
    const float x = a.x + static_cast<float>(t.keys[k].time / span) * width;
    dl->AddRectFilled(ImVec2(x - 2, a.y), ImVec2(x + 2, a.y + height),
                      static_cast<int>(k) == doc.keys.selected_key ? IM_COL32(255, 220, 80, 255)
                                                                   : IM_COL32(200, 200, 200, 255));
  }
  const float cx = a.x + static_cast<float>(doc.keys.time / span) * width;
  dl->AddLine(ImVec2(cx, a.y), ImVec2(cx, a.y + height), IM_COL32(255, 80, 80, 255), 2.0f);
  ImGui::Dummy(ImVec2(width, height));
}

// The edited take's keys: pick one, delete, copy to the cursor, move; then the export.
void draw_puppet_key_list(PuppetPanelState& s, Document& doc, Workspace& ws, const Take& t) {
  ImGui::Text("Take \"%s\": %zu keys, %.2f s", t.name.c_str(), t.keys.size(), t.duration());
  draw_puppet_key_strip(t, doc);
  for (size_t k = 0; k < t.keys.size(); ++k) {
    char label[64];
    std::snprintf(label, sizeof label, "key %zu at %.2f s##puppetkey%zu", k + 1, t.keys[k].time, k);
    if (ImGui::Selectable(label, static_cast<int>(k) == doc.keys.selected_key)) {
      doc.keys.selected_key = static_cast<int>(k);
      s.move_to = static_cast<float>(t.keys[k].time);
      puppet_scrub_to(s, doc, t.keys[k].time);
    }
  }
  const int selected = doc.keys.selected_key;
  const bool has_key = selected >= 0 && selected < static_cast<int>(t.keys.size());
  if (!has_key) ImGui::BeginDisabled();
  if (ImGui::Button("Delete key")) doc.message = outcome_line(delete_key(doc, selected));
  ImGui::SameLine();
  if (ImGui::Button("Copy key to cursor") && has_key)
    doc.message = outcome_line(copy_key_to_cursor(doc, selected));
  ImGui::SetNextItemWidth(90);
  ImGui::DragFloat("##moveto", &s.move_to, 0.01f, 0.0f, 1000.0f, "%.2f s");
  ImGui::SameLine();
  if (ImGui::Button("Move key") && has_key && s.move_to >= 0.0f)
    doc.message = outcome_line(move_key(doc, selected, s.move_to));
  if (!has_key) ImGui::EndDisabled();
  // The one export (File > Export): the character with every take of the session.
  ImGui::TextWrapped("Export to %s", doc.export_path.c_str());
  if (ImGui::Button("Export (Ctrl+E)")) doc.message = export_document(ws);
}

}  // namespace

void draw_puppet_keyframes(PuppetPanelState& s, Document& doc, Workspace& ws) {
  ImGui::Separator();
  ImGui::TextUnformatted("Keyframes");
  const Take* t = edited_take(doc);
  const double duration = t ? t->duration() : 0.0;
  float time = static_cast<float>(doc.keys.time);
  ImGui::SetNextItemWidth(-80);
  if (ImGui::SliderFloat("time##puppet", &time, 0.0f,
                         static_cast<float>(std::max(duration + doc.keys.key_step, 1.0)), "%.2f s"))
    puppet_scrub_to(s, doc, time);
  if (ImGui::Button("Key (K)")) puppet_set_key_now(s, doc, ws);
  ImGui::SameLine();
  if (!t || t->keys.empty()) ImGui::BeginDisabled();
  if (ImGui::Button(s.playing ? "Stop##puppet" : "Play##puppet")) {
    s.playing = !s.playing;
    if (!s.playing) puppet_scrub_to(s, doc, doc.keys.time);
  }
  ImGui::SameLine();
  ImGui::Checkbox("Loop##puppet", &s.loop);
  if (!t || t->keys.empty()) ImGui::EndDisabled();
  ImGui::SameLine();
  float step = static_cast<float>(doc.keys.key_step);
  ImGui::SetNextItemWidth(70);
  if (ImGui::DragFloat("step##puppet", &step, 0.05f, 0.05f, 10.0f, "%.2f s")) doc.keys.key_step = step;
  t = edited_take(doc);  // the Key button may have made it
  if (t)
    draw_puppet_key_list(s, doc, ws, *t);
  else
    ImGui::TextDisabled("No keys yet: pose the character, then Key (K).");
}

}  // namespace tangible::app
