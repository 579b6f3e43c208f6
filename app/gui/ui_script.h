// Scripted input for the window (`tangible FILE --script ACTIONS.txt`): a file of actions, one a line, that
// click widgets by their ImGui label, drag in the 3D view (from pixels or from a named handle), press keys,
// wait for frames or the reduction, take screenshots, dump a JSON probe of the state and check it (`expect`).
// The syntax of every action is in app/gui/README.md ("Test hooks"); the verbs are one table
// (ui_script_verbs.cpp: name, word counts, what one frame of it does).
//
// Sections: ScriptValue -> ScriptRegistry (what panels publish) -> UiScript (the runner the loop calls; its
// state and verbs in ui_script_state.h).
//
// Panels publish what tests may read or do, by name, through script_registry():
//   script_registry().publish("puppet.reach_error", err);               // a value, refreshed every frame
//   script_registry().point("J3 wing_upper_R", {x, y});                 // a screen point: drag "@J3 ..."
//   script_registry().action("puppet.pin", [&](const ScriptArgs& a) {  // `action puppet.pin J5`
//     return std::string();                                             // "" = done, else the error
//   });
// publish/point are no-ops when no script runs (check active() before computing something costly).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/common/result.h"

struct ImGuiIO;

namespace tangible::app {

class Workspace;

// A published value: a number, a flag, a text or a list of numbers.
using ScriptValue = std::variant<double, bool, std::string, std::vector<double>>;
using ScriptArgs = std::vector<std::string>;
// Runs a named action with the words after its name; returns "" when done, else what went wrong.
using ScriptAction = std::function<std::string(const ScriptArgs&)>;

struct ScriptPoint {
  float x = 0.0f, y = 0.0f;  // window coordinates (ImGui display points; pixels at content scale 1)
};

// Named values, screen points and actions, published by the panels for the running script.
class ScriptRegistry {
 public:
  bool active() const { return active_; }
  void set_active(bool on) { active_ = on; }

  void publish(const std::string& name, ScriptValue value);
  void point(const std::string& name, ScriptPoint p);
  void action(const std::string& name, ScriptAction run);
  void forget_prefix(const std::string& prefix);  // drops values, points and actions whose name starts so

  const std::map<std::string, ScriptValue>& values() const { return values_; }
  const std::map<std::string, ScriptPoint>& points() const { return points_; }
  const std::map<std::string, ScriptAction>& actions() const { return actions_; }

 private:
  bool active_ = false;
  std::map<std::string, ScriptValue> values_;
  std::map<std::string, ScriptPoint> points_;
  std::map<std::string, ScriptAction> actions_;
};

ScriptRegistry& script_registry();  // the window's (one per process)

// One parsed line.
struct ScriptStep {
  int line = 0;                    // 1-based line in the file
  std::string verb;                // click, drag, key, ...
  std::vector<std::string> words;  // the rest of the line, quotes removed
  std::string text;                // the line as written (for messages)
};

// Splits a line into words: blanks separate, "double quotes" group (\" inside), # starts a comment.
Result<std::vector<std::string>> split_script_line(const std::string& line);
// Parses a whole script; errors name the file and line. Unknown verbs are errors here, not at run time.
Result<std::vector<ScriptStep>> parse_script(const std::string& text, const std::string& file);

// The runner. gui_app.cpp calls, every frame and in this order:
//   before_imgui_frame(io)  after the backend's NewFrame, before ImGui::NewFrame: injects mouse and keys
//   after_imgui_new_frame() right after ImGui::NewFrame: widget look-up
//   after_widgets(ws)       after the panels, before ImGui::Render: reads what the frame showed
//   after_render(ws, w, h)  after everything is drawn into the back buffer: screenshots, next action;
//                           returns false once the script has ended (then exit with exit_status()).
class UiScript {
 public:
  static Result<std::unique_ptr<UiScript>> load(const std::string& path);
  ~UiScript();

  void before_imgui_frame(ImGuiIO& io);
  void after_imgui_new_frame();
  void after_widgets(Workspace& ws);
  bool after_render(Workspace& ws, int framebuffer_width, int framebuffer_height);
  int exit_status() const { return status_; }
  // The running step is `idle`: the window paces its frames as without a script (frame_pacing.h).
  bool idling() const;

  struct State;  // the running action's progress (ui_script.cpp)

 private:
  UiScript() = default;
  std::string file_;
  std::vector<ScriptStep> steps_;
  std::unique_ptr<State> state_;
  int status_ = 0;
};

}  // namespace tangible::app
