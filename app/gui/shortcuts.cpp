#include "app/gui/shortcuts.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "app/gui/ui_script.h"

namespace tangible::app {

namespace {

using C = ShortcutChord;

C key(int code, bool ctrl = false, bool shift = false) { return {C::kKey, code, ctrl, shift, false}; }
C held(int code) { return {C::kHeldKey, code, false, false, true}; }
C drag(int button, bool shift = false, bool any = false) { return {C::kDrag, button, false, shift, any}; }
C click(int button) { return {C::kClick, button, false, false, true}; }

const std::vector<ShortcutSpec>& table() {
  // The Pose tab's rows are bound in puppet_panel.cpp (keys) and puppet_drag.cpp (the handles' gestures).
  static const std::vector<ShortcutSpec> kTable = {
      {Shortcut::kNew, "New: close the character", "anywhere", {key(GLFW_KEY_N, true)}},
      {Shortcut::kOpen, "Open a character or project", "anywhere", {key(GLFW_KEY_O, true)}},
      {Shortcut::kSave, "Save the project", "a character is open", {key(GLFW_KEY_S, true)}},
      {Shortcut::kExport,
       "Export the character with every take (File > Export)",
       "a character is open",
       {key(GLFW_KEY_E, true)}},
      {Shortcut::kQuit, "Quit (asks first when work would be lost)", "anywhere", {key(GLFW_KEY_Q, true)}},
      {Shortcut::kHelp, "Show or hide this list", "anywhere", {key(GLFW_KEY_F1)}},
      {Shortcut::kEscape,
       "Close the open menu or popup; cancel a dialog",
       "a menu, popup or dialog is open",
       {key(GLFW_KEY_ESCAPE)}},
      {Shortcut::kFrame, "Frame the character", "3D view", {key(GLFW_KEY_F)}},
      {Shortcut::kOrbitLeft, "Orbit left", "3D view", {held(GLFW_KEY_LEFT)}},
      {Shortcut::kOrbitRight, "Orbit right", "3D view", {held(GLFW_KEY_RIGHT)}},
      {Shortcut::kOrbitUp, "Orbit up", "3D view", {held(GLFW_KEY_UP)}},
      {Shortcut::kOrbitDown, "Orbit down", "3D view", {held(GLFW_KEY_DOWN)}},
      {Shortcut::kOrbitDrag, "Orbit the camera", "3D view", {drag(0)}},
      {Shortcut::kPanDrag,
       "Pan the camera",
       "3D view",
       {drag(1, false, true), drag(2, false, true), drag(0, true)}},
      {Shortcut::kZoom, "Zoom", "3D view", {{C::kWheel, 0, false, false, true}}},
      {Shortcut::kLiveKey,
       "Key: the device's pose as a key of the selected keyframe take",
       "Live tab, recording possible",
       {key(GLFW_KEY_K)}},
      {Shortcut::kPoseKey, "Key: the puppet's pose at the cursor", "Pose tab", {key(GLFW_KEY_K)}},
      {Shortcut::kUndo, "Undo the last pose edit", "Pose tab", {key(GLFW_KEY_Z, true)}},
      {Shortcut::kRedo, "Redo", "Pose tab", {key(GLFW_KEY_Z, true, true), key(GLFW_KEY_Y, true)}},
      {Shortcut::kPoseDrag,
       "Drag a bone handle: rotate it; an end handle: reach with it",
       "Pose tab, on a handle",
       {drag(0)}},
      {Shortcut::kTwistDrag,
       "Twist the bone about its own axis",
       "Pose tab, on a bone handle",
       {drag(0, true)}},
      {Shortcut::kPin,
       "Pin or unpin an end (it stays put while others move)",
       "Pose tab, on an end handle",
       {click(1)}},
      {Shortcut::kRootDrag, "Move the whole character", "Pose tab, on the root handle", {drag(0)}},
      {Shortcut::kTurnRootDrag, "Turn the whole character", "Pose tab, on the root handle", {drag(0, true)}},
  };
  return kTable;
}

std::string key_name(int code) {
  if (code >= GLFW_KEY_A && code <= GLFW_KEY_Z)
    return std::string(1, static_cast<char>('A' + code - GLFW_KEY_A));
  if (code >= GLFW_KEY_F1 && code <= GLFW_KEY_F12) return "F" + std::to_string(1 + code - GLFW_KEY_F1);
  switch (code) {
    case GLFW_KEY_ESCAPE:
      return "Escape";
    case GLFW_KEY_LEFT:
      return "Left arrow";
    case GLFW_KEY_RIGHT:
      return "Right arrow";
    case GLFW_KEY_UP:
      return "Up arrow";
    case GLFW_KEY_DOWN:
      return "Down arrow";
    default:
      return "key " + std::to_string(code);
  }
}

std::string chord_words(const C& c) {
  std::string mods = std::string(c.ctrl ? "Ctrl+" : "") + (c.shift ? "Shift+" : "");
  const char* buttons[] = {"left", "right", "middle"};
  const std::string button = c.code >= 0 && c.code < 3 ? buttons[c.code] : "button " + std::to_string(c.code);
  switch (c.kind) {
    case C::kKey:
    case C::kHeldKey:
      return mods + key_name(c.code);
    case C::kDrag:
      return mods +
             (mods.empty() ? std::string(1, static_cast<char>(std::toupper(button[0]))) + button.substr(1)
                           : button) +
             " drag";
    case C::kClick:
      return mods +
             (mods.empty() ? std::string(1, static_cast<char>(std::toupper(button[0]))) + button.substr(1)
                           : button) +
             "-click";
    case C::kWheel:
      return "Mouse wheel";
  }
  return "";
}

bool mods_match(const C& c) {
  const ImGuiIO& io = ImGui::GetIO();
  return c.any_mods || (io.KeyCtrl == c.ctrl && io.KeyShift == c.shift);
}

}  // namespace

const std::vector<ShortcutSpec>& shortcut_table() { return table(); }

const ShortcutSpec& shortcut_spec(Shortcut id) {
  for (const ShortcutSpec& s : table())
    if (s.id == id) return s;
  return table().front();  // every enumerator has its row (draw_shortcut_table's count shows a missing one)
}

std::string shortcut_keys(Shortcut id) {
  std::string words;
  for (const C& c : shortcut_spec(id).chords) words += (words.empty() ? "" : ", ") + chord_words(c);
  return words;
}

bool shortcut_pressed(Shortcut id, bool repeat) {
  for (const C& c : shortcut_spec(id).chords)
    if (c.kind == C::kKey && mods_match(c) && ImGui::IsKeyPressed(c.code, repeat)) return true;
  return false;
}

bool shortcut_down(Shortcut id) {
  for (const C& c : shortcut_spec(id).chords) {
    if (c.kind == C::kHeldKey && ImGui::IsKeyDown(c.code)) return true;
    if (c.kind == C::kDrag && mods_match(c) && ImGui::IsMouseDown(c.code)) return true;
    if (c.kind == C::kWheel && ImGui::GetIO().MouseWheel != 0.0f) return true;
  }
  return false;
}

bool shortcut_clicked(Shortcut id) {
  for (const C& c : shortcut_spec(id).chords)
    if (c.kind == C::kClick && mods_match(c) && ImGui::IsMouseClicked(c.code)) return true;
  return false;
}

bool close_popup_on_escape() {
  ImGuiContext& g = *GImGui;
  if (g.OpenPopupStack.empty() || !shortcut_pressed(Shortcut::kEscape, false)) return false;
  // Above the innermost modal (a dialog, which cancels on Escape itself): menus, combos, context popups.
  int keep = 0;
  for (int i = 0; i < g.OpenPopupStack.Size; ++i) {
    const ImGuiWindow* w = g.OpenPopupStack[i].Window;
    if (w && (w->Flags & ImGuiWindowFlags_Modal)) keep = i + 1;
  }
  if (keep >= g.OpenPopupStack.Size) return false;
  ImGui::ClosePopupToLevel(keep, true);
  return true;
}

void draw_shortcut_table() {
  std::string shown;
  int rows = 0;
  if (ImGui::BeginTable("shortcuts", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("Keys or mouse");
    ImGui::TableSetupColumn("What it does");
    ImGui::TableSetupColumn("When");
    ImGui::TableHeadersRow();
    for (const ShortcutSpec& s : table()) {
      const std::string keys = shortcut_keys(s.id);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(keys.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(s.does);
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", s.when);
      shown += keys + ": " + s.does + " (" + s.when + ")\n";
      ++rows;
    }
    ImGui::EndTable();
  }
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("help.shortcuts", shown);
    r.publish("help.shortcut_rows", static_cast<double>(rows));
    r.publish("help.shortcut_table", static_cast<double>(table().size()));
  }
}

}  // namespace tangible::app
