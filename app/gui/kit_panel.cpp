// Kit tab: pick one of the shipped kits (assets/kits/*.json) or edit the counts of joints and of each
// splitter type; editing turns the choice into "edited".
#include <imgui.h>

#include <algorithm>
#include <string>

#include "app/gui/layout_check.h"
#include "app/gui/panels.h"

namespace tangible::app {

void draw_kit_tab(Workspace& ws, UiState&) {
  const bool locked = ws.job.running();
  ImGui::BeginDisabled(locked);
  if (ws.shipped_kits.empty()) {
    ImGui::TextWrapped("No shipped kits found in assets/kits/: edit the counts below.");
  } else {
    const char* current = ws.kit_index >= 0 ? ws.shipped_kits[ws.kit_index].name.c_str() : "(edited)";
    ImGui::TextUnformatted("Shipped kit");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-FLT_MIN);
    if (ImGui::BeginCombo("##shipped kit", current)) {
      for (size_t i = 0; i < ws.shipped_kits.size(); ++i)
        if (ImGui::Selectable(ws.shipped_kits[i].name.c_str(), ws.kit_index == static_cast<int>(i)))
          ws.choose_kit(static_cast<int>(i));
      ImGui::EndCombo();
    }
  }
  ImGui::Separator();
  ImGui::Text("Kit: %s", ws.kit.name.c_str());
  bool edited = false;
  // Counts in a table (name, outlets, count), so long splitter names wrap in their column instead of
  // running off the panel after an input box.
  const float count_width = ImGui::GetFontSize() * 7.0f;
  if (ImGui::BeginTable("kit_counts", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("part");
    ImGui::TableSetupColumn("outlets", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("count", ImGuiTableColumnFlags_WidthFixed, count_width);
    ImGui::TableHeadersRow();
    const auto row = [&](const std::string& name, const std::string& outlets, int& count, int most) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", name.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(outlets.c_str());
      ImGui::TableNextColumn();
      ImGui::SetNextItemWidth(-FLT_MIN);
      const bool changed = ImGui::InputInt(("##" + name).c_str(), &count);
      count = std::clamp(count, 0, most);
      return changed;
    };
    edited |= row("joints", "1", ws.kit.joints, 64);
    for (size_t i = 0; i < ws.kit.splitters.size(); ++i) {
      SplitterType& type = ws.kit.splitters[i];
      ImGui::PushID(static_cast<int>(i));
      edited |= row(type.name + " splitters", std::to_string(type.outlet_directions.size()), type.count, 32);
      ImGui::PopID();
    }
    layout_check_table("Kit/counts");
    ImGui::EndTable();
  }
  if (ws.kit.splitters.empty()) ImGui::TextDisabled("this kit has no splitter types");
  if (edited) ws.kit_index = -1;
  ImGui::EndDisabled();
  if (locked) ImGui::TextDisabled("the kit is locked while a reduction runs");
}

}  // namespace tangible::app
