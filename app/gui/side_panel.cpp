// Side panel: a fixed window on the left, below the menu bar, full height minus the timeline. Shows a load
// error banner (with a Dismiss button) above the tabs: Inspect, Kit, Reduce,
// Instructions, Live, Pose and, for a character with blend shapes, Blend shapes (where a morph-only
// character opens).
#include <imgui.h>

#include "app/gui/layout_check.h"
#include "app/gui/panels.h"

namespace tangible::app {

void draw_side_panel(Workspace& ws, UiState& ui) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float width = ui.side_panel_width * ui.ui_scale;
  ImGui::SetNextWindowPos(vp->WorkPos);
  ImGui::SetNextWindowSize(ImVec2(width, vp->WorkSize.y));
  ImGui::Begin("Tangible", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (!ws.load_error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.45f, 0.08f, 0.08f, 1.0f));
    ImGui::BeginChild("load_error", ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 5), true);
    ImGui::TextUnformatted("Could not open the file:");
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(ws.load_error.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::SmallButton("Dismiss")) ws.load_error.clear();
    ImGui::EndChild();
    ImGui::PopStyleColor();
  }
  if (!ws.has_character()) {
    ImGui::TextWrapped("No character loaded. Use File > Open, drop a .glb/.gltf file onto the window, or pick a "
                       "recent file.");
    for (const auto& p : ws.recent.paths())
      if (ImGui::Selectable(p.c_str())) request_action(ws, ui, GuardedAction::kOpen, p);
  } else if (ImGui::BeginTabBar("steps", ImGuiTabBarFlags_FittingPolicyResizeDown)) {
    if (ui.tabs_for != ws.rig_ptr()) {
      ui.tabs_for = ws.rig_ptr();  // held: a new character never has the old one's address
      if (morph_only(ws.rig())) ui.select_tab = 6;
    }
    const char* drawn = "";
    if (ImGui::BeginTabItem("Inspect", nullptr, ui.select_tab == 0 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_inspect_tab(ws, ui);
      drawn = "Inspect";
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Kit", nullptr, ui.select_tab == 1 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_kit_tab(ws, ui);
      drawn = "Kit";
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Reduce", nullptr, ui.select_tab == 2 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_reduce_tab(ws, ui);
      drawn = "Reduce";
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Instructions", nullptr, ui.select_tab == 3 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_instructions_panel(ui.instructions, ws);
      drawn = "Instructions";
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Live", nullptr, ui.select_tab == 4 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_live_panel(ui.live, ws);
      drawn = "Live";
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Pose", nullptr, ui.select_tab == 5 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_puppet_panel(ui.puppet, ui.live, ws, ui.side_panel_width, ui.timeline_height, ui.ui_scale,
                        ImGui::GetIO().DeltaTime);
      drawn = "Pose";
      ImGui::EndTabItem();
    }
    if (blend_shapes_tab_wanted(ws) &&
        ImGui::BeginTabItem("Blend shapes", nullptr, ui.select_tab == 6 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_blend_shapes_panel(ui.blend_shapes, ws);
      drawn = "Blend shapes";
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
    ui.select_tab = -1;
    layout_check_window(std::string("side panel/") + drawn);
  }
  ImGui::End();
}

}  // namespace tangible::app
