// The window's panels (see README.md for the layout). Each draws one part of the Workspace with ImGui
// and changes it only through its fields and actions.
#pragma once

#include "app/gui/file_browser.h"
#include "app/gui/instructions_panel.h"
#include "app/gui/live_panel.h"
#include "app/gui/workspace.h"

namespace tangible::app {

struct UiState {
  FileBrowser browser{{".glb", ".gltf", ".json"}};
  float side_panel_width = 380.0f;  // UI points
  float timeline_height = 0.0f;     // set by draw_timeline, UI points
  bool show_skeleton = true;
  bool show_grid = true;
  float mesh_opacity = 1.0f;
  bool quit = false;
  float ui_scale = 1.0f;  // content scale (high-DPI)
  int select_tab = -1;    // 0 Inspect, 1 Kit, 2 Reduce, 3 Instructions, 4 Live: selected next frame
  InstructionsPanelState instructions;  // owns GL resources: destroyed with the UiState, before the context
  LivePanelState live;
};

void draw_menu_bar(Workspace& ws, UiState& ui);       // menu_bar.cpp: File, View
void draw_side_panel(Workspace& ws, UiState& ui);     // side_panel.cpp: load error + tabs
void draw_inspect_tab(Workspace& ws, UiState& ui);    // inspect_panel.cpp
void draw_kit_tab(Workspace& ws, UiState& ui);        // kit_panel.cpp
void draw_reduce_tab(Workspace& ws, UiState& ui);     // reduce_panel.cpp
void draw_timeline(Workspace& ws, UiState& ui);       // inspect_panel.cpp: bottom playback bar

}  // namespace tangible::app
