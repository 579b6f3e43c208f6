// Finding a widget of the ImGui window by its label, for the scripted input (ui_script.h).
//
// Widgets are found by the ImGui id their label hashes to (ImHashStr, as ImGui itself does), tried against
// the id scopes that exist on screen: every window, every tab bar and every tab, and the menu bars' scope. A
// candidate id is confirmed, and its rectangle read, by making it the navigation id for one frame (ImGui then
// reports NavIdIsAlive and stores the item's rectangle in its window's NavRectRel, relative to the window's
// content start). Debian's libimgui (1.86) is built without the test engine's item hooks, which is why it is
// done this way.
#pragma once

#include <imgui.h>
#include <imgui_internal.h>

#include <string>
#include <vector>

namespace tangible::app {

// Named (not anonymous): UiScript::State, which has external linkage, holds these types.
namespace ui_script_detail {

struct ScriptWidgetCandidate {
  ImGuiID id = 0;
  ImGuiWindow* window = nullptr;
  ImGuiNavLayer layer = ImGuiNavLayer_Main;  // menu bars' items are in the menu layer
};

struct ScriptWidgetInfo {
  bool found = false;
  ImRect rect;
  bool hovered = false;
  bool disabled = false;
  float outside_px = 0.0f;  // how far it stuck out of its window's visible area when first found (before
                            // any scroll into view): <= 0 when fully visible (layout_check.h)
};

// Splits "a/b/c" at unescaped slashes ("\/" is a slash inside a label).
std::vector<std::string> script_widget_path(const std::string& ref);
// The id of parts[first..] hashed in turn from `seed`, as nested ImGui ids.
ImGuiID hash_widget_path(const std::vector<std::string>& parts, size_t first, ImGuiID seed);
// Every (id, window) the reference may name, most likely first: inside the selected tab of each tab bar,
// directly in a window, a menu bar's item, a tab of a tab bar, inside a tab that is not selected.
std::vector<ScriptWidgetCandidate> script_widget_candidates(const std::string& ref);

}  // namespace ui_script_detail
}  // namespace tangible::app
