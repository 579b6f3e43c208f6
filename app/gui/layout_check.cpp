#include "app/gui/layout_check.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>

#include "app/gui/ui_script.h"

namespace tangible::app {

namespace {

LayoutOverflow g_layout_worst{-1e9f, ""};

void note_overflow(float pixels, const std::string& where) {
  if (pixels > g_layout_worst.pixels) g_layout_worst = {pixels, where};
}

}  // namespace

void layout_check_window(const std::string& where) {
  const ImGuiWindow* w = ImGui::GetCurrentWindowRead();
  if (!w) return;
  // CursorMaxPos: the right edge of the widest item this frame; WorkRect: the visible content area.
  note_overflow(w->DC.CursorMaxPos.x - w->WorkRect.Max.x, where);
}

void layout_check_table(const std::string& where) {
  const ImGuiTable* t = ImGui::GetCurrentTable();
  if (!t) return;
  for (int c = 0; c < t->ColumnsCount; ++c) {
    const ImGuiTableColumn& col = t->Columns[c];
    if (!col.IsEnabled || !col.IsVisibleX) continue;
    const float content = std::max(col.ContentMaxXFrozen, col.ContentMaxXUnfrozen);
    note_overflow(content - col.ClipRect.Max.x, where + " column " + std::to_string(c + 1));
    // A header's label is cut with an ellipsis at its column's edge; Ideal is its uncut width.
    note_overflow(col.ContentMaxXHeadersIdeal - col.ClipRect.Max.x,
                  where + " header " + std::to_string(c + 1));
  }
}

float layout_item_outside(const ImGuiWindow* window, float x0, float y0, float x1, float y1) {
  if (!window) return 1e9f;
  ImRect shown = window->InnerClipRect;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  shown.ClipWith(ImRect(vp->Pos, ImVec2(vp->Pos.x + vp->Size.x, vp->Pos.y + vp->Size.y)));
  return std::max({shown.Min.x - x0, shown.Min.y - y0, x1 - shown.Max.x, y1 - shown.Max.y});
}

void layout_check_frame_end() {
  ScriptRegistry& r = script_registry();
  if (r.active()) {
    r.publish("layout.overflow_px", static_cast<double>(g_layout_worst.pixels));
    r.publish("layout.overflow_where", g_layout_worst.where);
  }
  g_layout_worst = {-1e9f, ""};
}

}  // namespace tangible::app
