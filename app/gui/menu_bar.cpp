// Menu bar: File (open, recent, save project, quit) and View (overlays, camera).
// Keyboard shortcuts use GLFW key codes, which the ImGui 1.86 GLFW backend puts in io.KeysDown ('O' ==
// GLFW_KEY_O).
#include <imgui.h>

#include <filesystem>

#include "app/assets_dir.h"
#include "app/gui/panels.h"

namespace tangible::app {

void draw_menu_bar(Workspace& ws, UiState& ui) {
  bool open_browser = false;
  if (ImGui::BeginMainMenuBar()) {
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Open...", "Ctrl+O")) open_browser = true;
      if (ImGui::MenuItem("Open demo dragon")) ws.open(demo_character_path());
      if (ImGui::BeginMenu("Recent", !ws.recent.paths().empty())) {
        std::string chosen;
        for (const auto& p : ws.recent.paths())
          if (ImGui::MenuItem(p.c_str())) chosen = p;
        ImGui::Separator();
        if (ImGui::MenuItem("Clear list")) ws.recent.clear();
        ImGui::EndMenu();
        if (!chosen.empty()) ws.open(chosen);
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Save project", "Ctrl+S", false, ws.has_character())) ws.save_project();
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) ui.quit = true;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      ImGui::MenuItem("Skeleton", nullptr, &ui.show_skeleton);
      if (ws.has_character())
        ImGui::MenuItem("Control bones", nullptr, &ws.scene().skeleton_pass().show_control_bones);
      ImGui::MenuItem("Ground grid", nullptr, &ui.show_grid);
      ImGui::SetNextItemWidth(120 * ui.ui_scale);
      ImGui::SliderFloat("Mesh opacity", &ui.mesh_opacity, 0.0f, 1.0f);
      if (ImGui::MenuItem("Frame character", "F")) ws.frame_camera();
      ImGui::EndMenu();
    }
    if (!ws.status_line.empty()) {
      ImGui::SameLine(ImGui::GetWindowWidth() * 0.45f);
      ImGui::TextDisabled("%s", ws.status_line.c_str());
    }
    ImGui::EndMainMenuBar();
  }
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed('O')) open_browser = true;
  if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed('S') && ws.has_character()) ws.save_project();
  if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed('Q')) ui.quit = true;
  if (open_browser) {
    std::string start =
        ws.has_character() ? std::filesystem::path(ws.rig().source_path).parent_path().string() : "";
    ui.browser.open(start);
  }
  if (ui.browser.draw("Open a character or project")) ws.open(ui.browser.picked());
}

}  // namespace tangible::app
