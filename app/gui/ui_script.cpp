// Scripted input for the window: running a parsed script (ui_script_parse.cpp) frame by frame: input
// injection, widget clicks (widgets found by ui_script_widgets.h), probes, checks and screenshots. The click
// itself is a real mouse click at the centre of the widget's rectangle: hover (one frame, which also tells
// whether the item is disabled), press, release.
#include "app/gui/ui_script.h"

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <nlohmann/json.hpp>

#include "app/gui/ui_script_state.h"
#include "app/gui/ui_script_widgets.h"
#include "app/gui/workspace.h"
#include "render/gl.h"
#include "render/image_io.h"
#include "render/render_target.h"

namespace tangible::app {

void ScriptRegistry::publish(const std::string& name, ScriptValue value) {
  if (active_) values_[name] = std::move(value);
}
void ScriptRegistry::point(const std::string& name, ScriptPoint p) {
  if (active_) points_[name] = p;
}
void ScriptRegistry::action(const std::string& name, ScriptAction run) { actions_[name] = std::move(run); }
void ScriptRegistry::forget_prefix(const std::string& prefix) {
  const auto drop = [&](auto& map) {
    for (auto it = map.lower_bound(prefix); it != map.end() && it->first.rfind(prefix, 0) == 0;)
      it = map.erase(it);
  };
  drop(values_);
  drop(points_);
  drop(actions_);
}

ScriptRegistry& script_registry() {
  static ScriptRegistry registry;
  return registry;
}

using namespace ui_script_detail;

Result<std::unique_ptr<UiScript>> UiScript::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error("cannot read script " + path);
  std::stringstream text;
  text << in.rdbuf();
  auto steps = parse_script(text.str(), path);
  if (!steps) return Error(steps.error());
  std::unique_ptr<UiScript> script(new UiScript());
  script->file_ = path;
  script->steps_ = std::move(*steps);
  script->state_ = std::make_unique<State>();
  script_registry().set_active(true);
  return script;
}

UiScript::~UiScript() { script_registry().set_active(false); }

bool UiScript::idling() const {
  return state_->step < steps_.size() && state_->started && steps_[state_->step].verb == "idle";
}

void UiScript::before_imgui_frame(ImGuiIO& io) {
  State& s = *state_;
  if (s.real_input) return;  // `real_input`: the X server's mouse and keys (e.g. xdotool) reach the window
  io.MousePos = s.mouse;
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = s.buttons[b];
  for (int b = 3; b < 5; ++b) io.MouseDown[b] = false;
  io.MouseWheel = s.wheel;
  s.wheel = 0.0f;
  io.KeyCtrl = s.mods.ctrl;
  io.KeyShift = s.mods.shift;
  io.KeyAlt = s.mods.alt;
  io.KeySuper = s.mods.super;
  io.KeysDown[GLFW_KEY_LEFT_CONTROL] = s.mods.ctrl;
  io.KeysDown[GLFW_KEY_LEFT_SHIFT] = s.mods.shift;
  io.KeysDown[GLFW_KEY_LEFT_ALT] = s.mods.alt;
  io.KeysDown[GLFW_KEY_LEFT_SUPER] = s.mods.super;
  for (int k = GLFW_KEY_SPACE; k <= GLFW_KEY_LAST && k < 512; ++k)
    if (k < GLFW_KEY_LEFT_SHIFT || k > GLFW_KEY_RIGHT_SUPER)
      io.KeysDown[k] = std::find(s.keys_down.begin(), s.keys_down.end(), k) != s.keys_down.end();
  for (unsigned c : s.chars) io.AddInputCharacter(c);
  s.chars.clear();
}

void UiScript::after_imgui_new_frame() {
  State& s = *state_;
  if (!s.probing) return;
  ImGuiContext& g = *GImGui;
  const ScriptWidgetCandidate& c = s.candidates[s.candidate];
  s.saved_nav_window = g.NavWindow;
  g.NavId = c.id;
  g.NavWindow = c.window;
  g.NavLayer = c.layer;
  g.NavIdIsAlive = false;
  g.NavDisableHighlight = true;
}

void UiScript::after_widgets(Workspace& ws) {
  State& s = *state_;
  ImGuiContext& g = *GImGui;
  if (s.probing) {
    const ScriptWidgetCandidate& c = s.candidates[s.candidate];
    if (g.NavIdIsAlive && g.NavId == c.id) {
      ImGuiWindow* w = g.NavWindow ? g.NavWindow : c.window;
      // NavRectRel is relative to the window's content start (ImGui 1.85+), not to its position.
      const ImRect r = ImGui::WindowRectRelToAbs(w, w->NavRectRel[c.layer]);
      s.found = {c.id, w};
      s.info.found = true;
      s.info.rect = r;
    }
    g.NavId = 0;
    g.NavIdIsAlive = false;
    g.NavDisableHighlight = true;
    g.NavWindow = s.saved_nav_window;
  }
  if (s.info.found && g.HoveredId == s.found.id) {
    s.info.hovered = true;
    s.info.disabled = g.HoveredIdDisabled;
  }
  // Built-in values: what the workspace shows.
  ScriptRegistry& r = script_registry();
  r.publish("frame", static_cast<double>(s.frame));
  r.publish("job.running", ws.job.running());
  r.publish("plan.ready", ws.plan.has_value());
  r.publish("plan.parts", ws.plan ? static_cast<double>(ws.plan->parts.size()) : 0.0);
  r.publish("status_line", ws.status_line);
  r.publish("load_error", ws.load_error);
  r.publish("reduction_error", ws.reduction_error);
  if (ws.has_character()) {
    std::vector<double> joints;
    for (const Eigen::Matrix4d& m : ws.scene().world())
      for (int k = 0; k < 3; ++k) joints.push_back(m(k, 3));
    r.publish("scene.joint_positions", std::move(joints));
  }
}


bool UiScript::after_render(Workspace& ws, int framebuffer_width, int framebuffer_height) {
  State& s = *state_;
  ++s.frame;
  const auto now = std::chrono::steady_clock::now();
  const auto fail = [&](const ScriptStep& step, const std::string& why) {
    std::fprintf(stderr, "tangible: script %s:%d: %s\n  -> %s\n", file_.c_str(), step.line, step.text.c_str(),
                 why.c_str());
    status_ = 1;
    return false;
  };
  if (std::chrono::duration<double>(now - s.began).count() > s.timeout_seconds && s.step < steps_.size())
    return fail(steps_[s.step], "script timed out after " + std::to_string(s.timeout_seconds) + " s");

  // Runs steps until one needs more frames.
  while (s.step < steps_.size()) {
    const ScriptStep& step = steps_[s.step];
    const bool first = !s.started;
    if (first) {
      s.started = true;
      s.phase = 0;
      s.step_began = now;
    } else {
      ++s.phase;
    }
    const ScriptVerb* verb = find_script_verb(step.verb);  // parse_script checked the verbs
    if (!verb) return fail(step, "unknown action '" + step.verb + "'");
    VerbContext c{s,  step, step.words, first, std::chrono::duration<double>(now - s.step_began).count(),
                  ws, framebuffer_width, framebuffer_height, {}};
    const StepRun run = verb->run(c);
    if (run == StepRun::kFail) return fail(step, c.error);
    if (run == StepRun::kFrame) return true;
    ++s.step;
    s.started = false;
  }
  std::fprintf(stderr, "tangible: script %s: all %zu actions done (%d frames)\n", file_.c_str(),
               steps_.size(), s.frame);
  return false;
}

}  // namespace tangible::app
