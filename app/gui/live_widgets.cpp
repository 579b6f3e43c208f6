#include "app/gui/live_widgets.h"

#include "app/gui/ui_script.h"

namespace tangible::app {

// A tooltip for the item just drawn, when hovered; a running script reads it as live.tooltip.
void item_tooltip(const char* text) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::SetTooltip("%s", text);
  if (ScriptRegistry& r = script_registry(); r.active()) r.publish("live.tooltip", std::string(text));
}

// The item just drawn as a screen point a script can `move` to (`@live.NAME`), e.g. a text with a tooltip.
void publish_item_point(const char* name) {
  ScriptRegistry& r = script_registry();
  if (!r.active()) return;
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  r.point(name, {0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y)});
}

// Coloured or greyed text that wraps at the panel's edge (TextColored/TextDisabled do not wrap).
void text_wrapped_coloured(const ImVec4& colour, const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}
void text_wrapped_disabled(const std::string& text) {
  text_wrapped_coloured(ImGui::GetStyle().Colors[ImGuiCol_TextDisabled], text);
}
// After the last item: the text on the same line when it fits there, else wrapped on the next.
void text_disabled_beside(const std::string& text) {
  const float width = ImGui::CalcTextSize(text.c_str()).x;
  ImGui::SameLine();
  if (ImGui::GetContentRegionAvail().x < width) ImGui::NewLine();
  text_wrapped_disabled(text);
}

}  // namespace tangible::app
