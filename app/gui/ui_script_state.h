// The scripted input's runner state and verbs, shared by ui_script.cpp (the per-frame hooks),
// ui_script_values.cpp (values, points, conditions), ui_script_verbs.cpp (one function per verb, in one
// table) and ui_script_parse.cpp (the table's word counts). Internal to app/gui/.
#pragma once

#include <imgui.h>
#include <imgui_internal.h>

#include <cfloat>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/gui/ui_script.h"
#include "app/gui/ui_script_widgets.h"

namespace tangible::app {

// Named (not anonymous): UiScript::State, which has external linkage, holds these types.
namespace ui_script_detail {

struct ScriptModifiers {
  bool ctrl = false, shift = false, alt = false, super = false;
};

// GLFW key code of a key name ("a", "f", "space", "delete", "f5", "left", ...); -1 when unknown.
int script_key_code(const std::string& name);
// "ctrl+shift" -> modifiers; false when a word is not a modifier.
bool parse_script_modifiers(const std::string& text, ScriptModifiers& m);
bool parse_script_number(const std::string& text, double& out);
std::string script_value_text(const ScriptValue& v);
nlohmann::ordered_json script_value_json(const ScriptValue& v);
// A point word: "X,Y", "@NAME", "@NAME:DX,DY"; `base` is used for "+DX,DY".
bool parse_script_point(const std::string& word, const ImVec2* base, ImVec2& out, std::string& error);
// Looks a value up: a published one, or a saved one ($KEY); NAME[i] picks an element of a list.
bool lookup_script_value(const std::string& word, const std::map<std::string, ScriptValue>& saved,
                         ScriptValue& out, std::string& error);
// Evaluates NAME OP VALUE [tol=T]; returns "" when true, else why not.
std::string check_script_condition(const std::vector<std::string>& w,
                                   const std::map<std::string, ScriptValue>& saved);

}  // namespace ui_script_detail

struct UiScript::State {
  using ScriptModifiers = ui_script_detail::ScriptModifiers;
  using ScriptWidgetCandidate = ui_script_detail::ScriptWidgetCandidate;
  using ScriptWidgetInfo = ui_script_detail::ScriptWidgetInfo;
  size_t step = 0;
  bool started = false;  // the current step has begun
  int phase = 0;         // frames spent in the current step
  int frame = 0;         // frames since the script began
  std::chrono::steady_clock::time_point began = std::chrono::steady_clock::now();
  double timeout_seconds = 600.0;
  std::chrono::steady_clock::time_point step_began = began;

  // Input injected into the next frames.
  ImVec2 mouse{-FLT_MAX, -FLT_MAX};
  bool buttons[3] = {false, false, false};
  float wheel = 0.0f;
  ScriptModifiers mods;
  std::vector<int> keys_down;
  std::vector<unsigned> chars;
  bool real_input = false;  // after `real_input`: nothing injected, the window reads the X server's input
  int idle_from_frame = 0;  // the frame an `idle` step began

  // Widget look-up of the current step.
  std::string widget_ref;
  std::vector<ScriptWidgetCandidate> candidates;
  size_t candidate = 0;
  bool probing = false;  // the navigation id is set to candidates[candidate] this frame
  ScriptWidgetCandidate found;
  ScriptWidgetInfo info;
  std::map<std::string, nlohmann::ordered_json> widgets_seen;  // for the probe dump

  // Drag / key sequences.
  ImVec2 from, to;
  int drag_frames = 10;
  int button = 0;
  std::vector<std::pair<ScriptModifiers, int>> key_presses;

  std::map<std::string, ScriptValue> saved;  // `save NAME as KEY` -> $KEY
  int scroll_tries = 0;                      // scrolls to bring the looked-up widget into view
  float first_outside = 0.0f;                // the looked-up widget's overflow before any scroll
  int stage = 0;                             // sub-step of click/hover
  ImGuiWindow* saved_nav_window = nullptr;   // restored after a look-up frame
};

namespace ui_script_detail {

// What one frame of a step did.
enum class StepRun {
  kFrame,  // needs another frame
  kDone,   // finished: the next step starts in this frame
  kFail,   // failed: VerbContext::error says why
};

// A verb's view of the running step.
struct VerbContext {
  UiScript::State& s;
  const ScriptStep& step;
  const std::vector<std::string>& w;  // step.words
  bool first;                         // the step's first frame
  double step_seconds;                // since the step began
  Workspace& ws;
  int framebuffer_width, framebuffer_height;
  std::string error;  // with StepRun::kFail
  StepRun fail(std::string why) {
    error = std::move(why);
    return StepRun::kFail;
  }
};

// The verbs: name, word counts after it (max -1: any) and what one frame of it does.
struct ScriptVerb {
  const char* name;
  int min_words, max_words;
  StepRun (*run)(VerbContext&);
};
const std::vector<ScriptVerb>& script_verbs();
const ScriptVerb* find_script_verb(const std::string& name);  // nullptr when unknown

}  // namespace ui_script_detail

}  // namespace tangible::app
