// The window's keys and mouse gestures: one table (shortcuts.cpp: what triggers it, what it does, when),
// which the input handling reads (shortcut_pressed / shortcut_down / shortcut_clicked) and Help > Keyboard
// shortcuts lists row by row, so that the list is every binding there is. Call inside an ImGui frame.
#pragma once

#include <string>
#include <vector>

namespace tangible::app {

enum class Shortcut {
  kNew,
  kOpen,
  kSave,
  kExport,
  kQuit,
  kHelp,
  kEscape,  // menus and windows
  kFrame,
  kOrbitLeft,
  kOrbitRight,
  kOrbitUp,
  kOrbitDown,  // 3D view, keys
  kOrbitDrag,
  kPanDrag,
  kZoom,     // 3D view, mouse
  kLiveKey,  // Live tab
  kPoseKey,
  kUndo,
  kRedo,
  kRedoY,
  kPoseDrag,
  kTwistDrag,
  kPin,
  kRootDrag,
  kTurnRootDrag,  // Pose tab
};

// One way to trigger a shortcut.
struct ShortcutChord {
  enum Kind { kKey, kHeldKey, kDrag, kClick, kWheel } kind = kKey;
  int code = 0;  // GLFW key (kKey, kHeldKey) or mouse button 0 left, 1 right, 2 middle (kDrag, kClick)
  bool ctrl = false, shift = false;
  bool any_mods = false;  // the modifiers do not matter (else they must be exactly ctrl / shift)
};

struct ShortcutSpec {
  Shortcut id;
  const char* does;  // what it does: "Undo the last pose edit"
  const char* when;  // where or when it works: "anywhere", "3D view", "Pose tab"
  std::vector<ShortcutChord> chords;
};

const std::vector<ShortcutSpec>& shortcut_table();
const ShortcutSpec& shortcut_spec(Shortcut id);
// The chords in words, as the Help window and the menus show them: "Ctrl+Shift+Z", "Right drag, Shift+left
// drag".
std::string shortcut_keys(Shortcut id);

// This frame: a key chord pressed (`repeat`: also the key's auto-repeat), a held key or a drag's button
// down (kWheel: the wheel turned), a click chord's button clicked.
bool shortcut_pressed(Shortcut id, bool repeat = true);
bool shortcut_down(Shortcut id);
bool shortcut_clicked(Shortcut id);

// Escape (Shortcut::kEscape) closes the innermost open menu or popup that is not a dialog (the dialogs
// cancel on it themselves). Call right after ImGui::NewFrame(). True when it closed one.
bool close_popup_on_escape();

// The table in the current window (Help > Keyboard shortcuts); a running script reads the rows shown as
// help.shortcuts (one "KEYS: does (when)" a line) and help.shortcut_rows / help.shortcut_table (counts).
void draw_shortcut_table();

}  // namespace tangible::app
