#include "app/gui/ui_script_widgets.h"

namespace tangible::app::ui_script_detail {

// Splits "a/b/c" at unescaped slashes ("\/" is a slash inside a label).
std::vector<std::string> script_widget_path(const std::string& ref) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < ref.size(); ++i) {
    if (ref[i] == '\\' && i + 1 < ref.size() && ref[i + 1] == '/') {
      parts.back() += '/';
      ++i;
    } else if (ref[i] == '/') {
      parts.emplace_back();
    } else {
      parts.back() += ref[i];
    }
  }
  return parts;
}

ImGuiID hash_widget_path(const std::vector<std::string>& parts, size_t first, ImGuiID seed) {
  for (size_t i = first; i < parts.size(); ++i) seed = ImHashStr(parts[i].c_str(), 0, seed);
  return seed;
}

// Every (id, window) the reference may name, most likely first: inside the selected tab of each tab bar,
// directly in a window, a tab of a tab bar, inside a tab that is not selected.
std::vector<ScriptWidgetCandidate> script_widget_candidates(const std::string& ref) {
  ImGuiContext& g = *GImGui;
  const std::vector<std::string> parts = script_widget_path(ref);
  std::vector<ScriptWidgetCandidate> out;
  const auto add = [&](ImGuiID id, ImGuiWindow* w, ImGuiNavLayer layer = ImGuiNavLayer_Main) {
    for (const ScriptWidgetCandidate& c : out)
      if (c.id == id && c.window == w) return;
    out.push_back({id, w, layer});
  };
  std::vector<ImGuiWindow*> windows;
  for (ImGuiWindow* w : g.Windows)
    if (w->WasActive && !w->Hidden) windows.push_back(w);
  // An explicit window name first: "Tangible/steps/Reduce".
  if (parts.size() > 1)
    if (ImGuiWindow* w = ImGui::FindWindowByName(parts[0].c_str())) add(hash_widget_path(parts, 1, w->ID), w);
  // The windows a tab bar is drawn in: those whose rectangle holds the bar (innermost first), also when the
  // window is scrolled so that the bar is out of view (its place before the scroll).
  struct BarSeeds {
    ImGuiTabBar* bar;
    std::vector<ImGuiWindow*> hosts;
  };
  std::vector<BarSeeds> bars;
  for (int n = 0; n < g.TabBars.GetMapSize(); ++n) {
    ImGuiTabBar* bar = g.TabBars.TryGetMapData(n);
    if (!bar || bar->PrevFrameVisible < g.FrameCount - 2) continue;
    BarSeeds seeds{bar, {}};
    for (auto it = windows.rbegin(); it != windows.rend(); ++it)
      if (const ImVec2 c = bar->BarRect.GetCenter();
          (*it)->Rect().Contains(c) ||
          (*it)->Rect().Contains(ImVec2(c.x + (*it)->Scroll.x, c.y + (*it)->Scroll.y)))
        seeds.hosts.push_back(*it);
    bars.push_back(std::move(seeds));
  }
  for (const BarSeeds& b : bars)
    for (ImGuiWindow* w : b.hosts) add(hash_widget_path(parts, 0, b.bar->SelectedTabId), w);
  for (auto it = windows.rbegin(); it != windows.rend(); ++it)
    add(hash_widget_path(parts, 0, (*it)->ID), *it);
  // Menu bars push "##menubar" (BeginMenuBar), so "File" of the main menu bar is found as well.
  for (auto it = windows.rbegin(); it != windows.rend(); ++it)
    if ((*it)->Flags & ImGuiWindowFlags_MenuBar)
      add(hash_widget_path(parts, 0, ImHashStr("##menubar", 0, (*it)->ID)), *it, ImGuiNavLayer_Menu);
  for (const BarSeeds& b : bars)
    for (ImGuiWindow* w : b.hosts) add(hash_widget_path(parts, 0, b.bar->ID), w);
  for (const BarSeeds& b : bars)
    for (const ImGuiTabItem& tab : b.bar->Tabs)
      if (tab.ID != b.bar->SelectedTabId)
        for (ImGuiWindow* w : b.hosts) add(hash_widget_path(parts, 0, tab.ID), w);
  return out;
}

}  // namespace tangible::app::ui_script_detail
