// Kit tab: pick one of the shipped kits (assets/kits/*.json) or edit the counts of joints and of each
// splitter type; editing turns the choice into "edited".
#include <imgui.h>

#include "app/gui/panels.h"

namespace tangible::app {

void draw_kit_tab(Workspace& ws, UiState&) {
  const bool locked = ws.job.running();
  ImGui::BeginDisabled(locked);
  if (ws.shipped_kits.empty()) {
    ImGui::TextWrapped("No shipped kits found in assets/kits/: edit the counts below.");
  } else {
    const char* current = ws.kit_index >= 0 ? ws.shipped_kits[ws.kit_index].name.c_str() : "(edited)";
    if (ImGui::BeginCombo("shipped kit", current)) {
      for (size_t i = 0; i < ws.shipped_kits.size(); ++i)
        if (ImGui::Selectable(ws.shipped_kits[i].name.c_str(), ws.kit_index == static_cast<int>(i)))
          ws.choose_kit(static_cast<int>(i));
      ImGui::EndCombo();
    }
  }
  ImGui::Separator();
  ImGui::Text("Kit: %s", ws.kit.name.c_str());
  bool edited = false;
  edited |= ImGui::InputInt("joints", &ws.kit.joints);
  ws.kit.joints = std::clamp(ws.kit.joints, 0, 64);
  if (ws.kit.splitters.empty()) ImGui::TextDisabled("this kit has no splitter types");
  for (size_t i = 0; i < ws.kit.splitters.size(); ++i) {
    SplitterType& type = ws.kit.splitters[i];
    ImGui::PushID(static_cast<int>(i));
    const std::string label = type.name + " splitters (" + std::to_string(type.outlet_directions.size()) + " outlets)";
    edited |= ImGui::InputInt(label.c_str(), &type.count);
    type.count = std::clamp(type.count, 0, 32);
    ImGui::PopID();
  }
  if (edited) ws.kit_index = -1;
  ImGui::EndDisabled();
  if (locked) ImGui::TextDisabled("the kit is locked while a reduction runs");
}

}  // namespace tangible::app
