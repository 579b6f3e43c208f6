// layout_check: finds text and widgets cut off at the edge of a fixed-size panel or a table column (cells and
// header labels), the way a user sees it at the default window size. Panels call layout_check_window()
// before ImGui::End() and layout_check_table() before ImGui::EndTable(); each frame the worst overflow (in
// pixels) and where it is are published for the scripted tests (ui_script.h: "layout.overflow_px",
// "layout.overflow_where").
#pragma once

#include <string>

struct ImGuiWindow;

namespace tangible::app {

// The current window's widest item against its visible width. `where`: "side panel/Kit".
void layout_check_window(const std::string& where);
// The current table's columns: any cell wider than its column. Call before ImGui::EndTable().
void layout_check_table(const std::string& where);

struct LayoutOverflow {
  float pixels = 0.0f;  // how far the widest item sticks out; <= 0 when everything fits
  std::string where;    // "" when nothing was checked
};
// How far (pixels, the largest of the four sides) the rectangle [x0,x1] x [y0,y1] (window coordinates) sticks
// out of what `window` shows of its contents (its inner clip rectangle, within the display): <= 0 when the
// item is fully visible without scrolling. For the scripted check `expect widget LABEL visible`.
float layout_item_outside(const ImGuiWindow* window, float x0, float y0, float x1, float y1);

// Publishes this frame's worst overflow (layout.overflow_px, layout.overflow_where) and starts the next frame.
void layout_check_frame_end();

}  // namespace tangible::app
