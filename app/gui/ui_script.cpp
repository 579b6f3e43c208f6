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

// Named (not anonymous): UiScript::State, which has external linkage, holds these types.
namespace ui_script_detail {

// GLFW key code of a key name ("a", "f", "space", "delete", "f5", "left", ...); -1 when unknown.
int script_key_code(const std::string& name) {
  if (name.size() == 1) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    if (c >= 'A' && c <= 'Z') return GLFW_KEY_A + (c - 'A');
    if (c >= '0' && c <= '9') return GLFW_KEY_0 + (c - '0');
  }
  struct Named {
    const char* name;
    int code;
  };
  static const Named kNames[] = {
      {"space", GLFW_KEY_SPACE},
      {"enter", GLFW_KEY_ENTER},
      {"return", GLFW_KEY_ENTER},
      {"escape", GLFW_KEY_ESCAPE},
      {"esc", GLFW_KEY_ESCAPE},
      {"tab", GLFW_KEY_TAB},
      {"backspace", GLFW_KEY_BACKSPACE},
      {"delete", GLFW_KEY_DELETE},
      {"del", GLFW_KEY_DELETE},
      {"insert", GLFW_KEY_INSERT},
      {"left", GLFW_KEY_LEFT},
      {"right", GLFW_KEY_RIGHT},
      {"up", GLFW_KEY_UP},
      {"down", GLFW_KEY_DOWN},
      {"home", GLFW_KEY_HOME},
      {"end", GLFW_KEY_END},
      {"pageup", GLFW_KEY_PAGE_UP},
      {"pagedown", GLFW_KEY_PAGE_DOWN},
      {"comma", GLFW_KEY_COMMA},
      {"period", GLFW_KEY_PERIOD},
      {"minus", GLFW_KEY_MINUS},
      {"equal", GLFW_KEY_EQUAL},
      {"slash", GLFW_KEY_SLASH},
      {"leftbracket", GLFW_KEY_LEFT_BRACKET},
      {"rightbracket", GLFW_KEY_RIGHT_BRACKET},
  };
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const Named& n : kNames)
    if (lower == n.name) return n.code;
  if (lower.size() >= 2 && lower[0] == 'f') {
    const int f = std::atoi(lower.c_str() + 1);
    if (f >= 1 && f <= 12) return GLFW_KEY_F1 + f - 1;
  }
  return -1;
}

struct ScriptModifiers {
  bool ctrl = false, shift = false, alt = false, super = false;
};

// "ctrl+shift" -> modifiers; false when a word is not a modifier.
bool parse_script_modifiers(const std::string& text, ScriptModifiers& m) {
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, '+')) {
    if (part == "ctrl")
      m.ctrl = true;
    else if (part == "shift")
      m.shift = true;
    else if (part == "alt")
      m.alt = true;
    else if (part == "super")
      m.super = true;
    else if (!part.empty())
      return false;
  }
  return true;
}

bool parse_script_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

std::string script_value_text(const ScriptValue& v) {
  if (const double* d = std::get_if<double>(&v)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", *d);
    return buf;
  }
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  const auto& vec = std::get<std::vector<double>>(v);
  std::string s = "[";
  for (size_t i = 0; i < vec.size() && i < 12; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%.9g", i ? ", " : "", vec[i]);
    s += buf;
  }
  if (vec.size() > 12) s += ", ... (" + std::to_string(vec.size()) + " numbers)";
  return s + "]";
}

nlohmann::ordered_json script_value_json(const ScriptValue& v) {
  if (const double* d = std::get_if<double>(&v))
    return std::isfinite(*d) ? nlohmann::ordered_json(*d) : nullptr;
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double d : std::get<std::vector<double>>(v)) a.push_back(d);
  return a;
}

}  // namespace ui_script_detail
using namespace ui_script_detail;

struct UiScript::State {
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
  size_t key_index = 0;

  std::map<std::string, ScriptValue> saved;  // `save NAME as KEY` -> $KEY
  int scroll_tries = 0;                      // scrolls to bring the looked-up widget into view
  int stage = 0;                             // sub-step of click/hover
  ImGuiWindow* saved_nav_window = nullptr;   // restored after a look-up frame
};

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

void UiScript::before_imgui_frame(ImGuiIO& io) {
  State& s = *state_;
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

namespace {

// A point word: "X,Y", "@NAME", "@NAME:DX,DY"; `base` is used for "+DX,DY".
bool parse_script_point(const std::string& word, const ImVec2* base, ImVec2& out, std::string& error) {
  const auto pair = [&](const std::string& t, ImVec2& p) {
    const size_t comma = t.find(',');
    double x = 0, y = 0;
    if (comma == std::string::npos || !parse_script_number(t.substr(0, comma), x) ||
        !parse_script_number(t.substr(comma + 1), y))
      return false;
    p = ImVec2(static_cast<float>(x), static_cast<float>(y));
    return true;
  };
  if (!word.empty() && word[0] == '@') {
    std::string name = word.substr(1);
    ImVec2 offset(0, 0);
    const size_t colon = name.rfind(':');
    if (colon != std::string::npos && pair(name.substr(colon + 1), offset)) name = name.substr(0, colon);
    const auto& points = script_registry().points();
    const auto it = points.find(name);
    if (it == points.end()) {
      error = "no point named '" + name + "' (published:";
      for (const auto& [n, p] : points) error += " '" + n + "'";
      error += ")";
      return false;
    }
    out = ImVec2(it->second.x + offset.x, it->second.y + offset.y);
    return true;
  }
  if (!word.empty() && word[0] == '+' && base) {
    ImVec2 d;
    if (!pair(word.substr(1), d)) {
      error = "bad offset '" + word + "' (want +DX,DY)";
      return false;
    }
    out = ImVec2(base->x + d.x, base->y + d.y);
    return true;
  }
  if (!pair(word, out)) {
    error = "bad point '" + word + "' (want X,Y or @NAME or @NAME:DX,DY)";
    return false;
  }
  return true;
}

// Looks a value up: a published one, or a saved one ($KEY); NAME[i] picks an element of a list.
bool lookup_script_value(const std::string& word, const std::map<std::string, ScriptValue>& saved,
                         ScriptValue& out, std::string& error) {
  std::string name = word;
  int index = -1;
  if (!name.empty() && name.back() == ']') {
    const size_t open = name.rfind('[');
    if (open != std::string::npos) {
      index = std::atoi(name.c_str() + open + 1);
      name = name.substr(0, open);
    }
  }
  const std::map<std::string, ScriptValue>* map = &script_registry().values();
  if (!name.empty() && name[0] == '$') {
    map = &saved;
    name = name.substr(1);
  }
  const auto it = map->find(name);
  if (it == map->end()) {
    error = "no value named '" + name + "'";
    if (map == &script_registry().values()) {
      error += " (published:";
      for (const auto& [n, v] : *map) error += " " + n;
      error += ")";
    }
    return false;
  }
  out = it->second;
  if (index >= 0) {
    const auto* vec = std::get_if<std::vector<double>>(&out);
    if (!vec || index >= static_cast<int>(vec->size())) {
      error = "'" + word + "': index out of range or not a list";
      return false;
    }
    const double element = (*vec)[static_cast<size_t>(index)];  // copied: assigning to `out` frees *vec
    out = element;
  }
  return true;
}

// A literal: number, true/false, $KEY, or text.
ScriptValue script_literal(const std::string& word, const std::map<std::string, ScriptValue>& saved) {
  if (!word.empty() && word[0] == '$') {
    ScriptValue v;
    std::string ignored;
    if (lookup_script_value(word, saved, v, ignored)) return v;
  }
  double d = 0;
  if (parse_script_number(word, d)) return d;
  if (word == "true") return true;
  if (word == "false") return false;
  return word;
}

// Evaluates NAME OP VALUE [tol=T]; returns "" when true, else why not.
std::string check_script_condition(const std::vector<std::string>& w,
                                   const std::map<std::string, ScriptValue>& saved) {
  ScriptValue lhs;
  std::string error;
  if (w.size() == 2 && w[1] == "exists") return lookup_script_value(w[0], saved, lhs, error) ? "" : error;
  if (w.size() < 3) return "want NAME OP VALUE";
  if (!lookup_script_value(w[0], saved, lhs, error)) return error;
  const std::string& op = w[1];
  const ScriptValue rhs = script_literal(w[2], saved);
  double tol = 1e-9;
  if (w.size() > 3) {
    if (w[3].rfind("tol=", 0) != 0 || !parse_script_number(w[3].substr(4), tol))
      return "bad tolerance '" + w[3] + "'";
  }
  const std::string shown =
      w[0] + " = " + script_value_text(lhs) + ", wanted " + op + " " + script_value_text(rhs);
  const auto as_number = [](const ScriptValue& v, double& d) {
    if (const double* p = std::get_if<double>(&v)) {
      d = *p;
      return true;
    }
    if (const bool* b = std::get_if<bool>(&v)) {
      d = *b ? 1.0 : 0.0;
      return true;
    }
    return false;
  };
  double a = 0, b = 0;
  if (as_number(lhs, a) && as_number(rhs, b)) {
    bool ok = false;
    if (op == "==")
      ok = a == b;
    else if (op == "!=")
      ok = a != b;
    else if (op == "<")
      ok = a < b;
    else if (op == "<=")
      ok = a <= b;
    else if (op == ">")
      ok = a > b;
    else if (op == ">=")
      ok = a >= b;
    else if (op == "~=")
      ok = std::abs(a - b) <= tol;
    else
      return "unknown comparison '" + op + "' for numbers";
    return ok ? "" : shown;
  }
  const auto* va = std::get_if<std::vector<double>>(&lhs);
  const auto* vb = std::get_if<std::vector<double>>(&rhs);
  if (va && vb) {
    double diff = va->size() == vb->size() ? 0.0 : INFINITY;
    for (size_t i = 0; i < va->size() && i < vb->size(); ++i)
      diff = std::max(diff, std::abs((*va)[i] - (*vb)[i]));
    bool ok = false;
    if (op == "==")
      ok = diff == 0.0;
    else if (op == "!=")
      ok = diff != 0.0;
    else if (op == "~=")
      ok = diff <= tol;
    else
      return "unknown comparison '" + op + "' for lists (==, !=, ~=)";
    char buf[64];
    std::snprintf(buf, sizeof buf, " (largest difference %.3g)", diff);
    return ok ? "" : shown + buf;
  }
  const auto* sa = std::get_if<std::string>(&lhs);
  const auto* sb = std::get_if<std::string>(&rhs);
  if (sa && sb) {
    bool ok = false;
    if (op == "==")
      ok = *sa == *sb;
    else if (op == "!=")
      ok = *sa != *sb;
    else if (op == "contains")
      ok = sa->find(*sb) != std::string::npos;
    else
      return "unknown comparison '" + op + "' for texts (==, !=, contains)";
    return ok ? "" : shown;
  }
  return "cannot compare " + script_value_text(lhs) + " with " + script_value_text(rhs);
}

}  // namespace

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

  // Runs steps until one needs more frames. Each branch returns (needs a frame) or finishes the step.
  while (s.step < steps_.size()) {
    const ScriptStep& step = steps_[s.step];
    const std::vector<std::string>& w = step.words;
    const bool first = !s.started;
    if (first) {
      s.started = true;
      s.phase = 0;
      s.step_began = now;
    } else {
      ++s.phase;
    }
    const double step_seconds = std::chrono::duration<double>(now - s.step_began).count();
    const std::string& v = step.verb;

    // Shared by click/hover/expect widget: find the widget (one frame per candidate), then hover it.
    // Returns 0 while looking, 1 when found and hovered, -1 when not found (error set).
    std::string error;
    const auto locate = [&](const std::string& ref) -> int {
      if (first) {
        s.widget_ref = ref;
        s.candidates = script_widget_candidates(ref);
        s.candidate = 0;
        s.scroll_tries = 0;
        s.found = {};
        s.info = ScriptWidgetInfo{};
        s.probing = !s.candidates.empty();
        if (!s.probing) {
          error = "no widget '" + ref + "' (nothing on screen to look in)";
          return -1;
        }
        return 0;
      }
      if (s.probing) {
        if (!s.info.found && s.scroll_tries > 0 && s.found.window) return 0;  // looking again after a scroll
        if (!s.info.found) {
          if (++s.candidate >= s.candidates.size()) {
            s.probing = false;
            error = "no widget '" + ref + "' on screen (tried " + std::to_string(s.candidates.size()) +
                    " id scopes; name a path like Window/tabbar/Tab/Label)";
            return -1;
          }
          return 0;
        }
        // Scrolled out of its window: scroll it into view and look again (a few times at most).
        ImGuiWindow* w = s.found.window;
        const ImVec2 centre = s.info.rect.GetCenter();
        if (w && !w->InnerClipRect.Contains(centre) && s.scroll_tries < 4) {
          ++s.scroll_tries;
          ImGui::SetScrollY(w, w->Scroll.y + (centre.y - w->InnerClipRect.GetCenter().y));
          s.info.found = false;
          return 0;
        }
        s.probing = false;
        s.mouse = centre;
        s.info.hovered = false;
        return 0;  // one frame with the mouse over it
      }
      s.widgets_seen[ref] = {{"x", s.info.rect.Min.x},
                             {"y", s.info.rect.Min.y},
                             {"w", s.info.rect.GetWidth()},
                             {"h", s.info.rect.GetHeight()},
                             {"enabled", s.info.hovered && !s.info.disabled},
                             {"hoverable", s.info.hovered}};
      return 1;
    };

    if (v == "click" || v == "hover") {
      // Stages: 0 look-up frames and one hover frame; 1 pressed; 2 released (the click happened).
      if (first) s.stage = 0;
      if (s.stage == 0) {
        const int r = locate(w[0]);
        if (r < 0) return fail(step, error);
        if (r == 0) return true;
        if (!s.info.hovered)
          return fail(step,
                      "widget '" + w[0] + "' is covered (the mouse over its centre hovers something else)");
        if (s.info.disabled) return fail(step, "widget '" + w[0] + "' is disabled");
        if (v == "click") {
          s.button = 0;
          if (w.size() > 1) {
            if (w[1] == "right")
              s.button = 1;
            else if (w[1] == "middle")
              s.button = 2;
            else if (w[1] != "left")
              return fail(step, "button is left, right or middle");
          }
          s.buttons[s.button] = true;
          s.stage = 1;
          return true;
        }
      } else if (s.stage == 1) {
        s.buttons[s.button] = false;
        s.stage = 2;
        return true;
      }
    } else if (v == "expect" && w[0] == "widget") {
      // expect widget LABEL enabled|disabled|exists|missing
      if (w.size() != 3) return fail(step, "want: expect widget LABEL enabled|disabled|exists|missing");
      const int r = locate(w[1]);
      if (r == 0) return true;
      const std::string& want = w[2];
      if (want == "missing") {
        if (r > 0) return fail(step, "widget '" + w[1] + "' is on screen");
      } else if (r < 0) {
        return fail(step, error);
      } else if (want == "enabled" && (!s.info.hovered || s.info.disabled)) {
        return fail(step, "widget '" + w[1] + "' is " + (s.info.hovered ? "disabled" : "covered"));
      } else if (want == "disabled" && !s.info.disabled) {
        return fail(step, "widget '" + w[1] + "' is enabled");
      } else if (want != "enabled" && want != "disabled" && want != "exists") {
        return fail(step, "unknown widget state '" + want + "'");
      }
    } else if (v == "move") {
      ImVec2 p;
      if (!parse_script_point(w[0], nullptr, p, error)) return fail(step, error);
      s.mouse = p;
      if (first) return true;
    } else if (v == "scroll") {
      ImVec2 p;
      double dy = 0;
      if (!parse_script_point(w[0], nullptr, p, error)) return fail(step, error);
      if (!parse_script_number(w[1], dy)) return fail(step, "bad wheel amount '" + w[1] + "'");
      if (first) {
        s.mouse = p;
        return true;
      }
      if (s.phase == 1) {
        s.wheel = static_cast<float>(dy);
        return true;
      }
    } else if (v == "drag") {
      // drag FROM TO [button=left|right|middle] [mods=shift+ctrl] [frames=N]
      if (first) {
        if (!parse_script_point(w[0], nullptr, s.from, error)) return fail(step, error);
        if (!parse_script_point(w[1], &s.from, s.to, error)) return fail(step, error);
        s.button = 0;
        s.drag_frames = 10;
        s.mods = {};
        for (size_t i = 2; i < w.size(); ++i) {
          double n = 0;
          if (w[i] == "button=right")
            s.button = 1;
          else if (w[i] == "button=middle")
            s.button = 2;
          else if (w[i] == "button=left")
            s.button = 0;
          else if (w[i].rfind("mods=", 0) == 0 && parse_script_modifiers(w[i].substr(5), s.mods)) {
          } else if (w[i].rfind("frames=", 0) == 0 && parse_script_number(w[i].substr(7), n) && n >= 1)
            s.drag_frames = static_cast<int>(n);
          else
            return fail(step, "unknown drag option '" + w[i] + "' (button=, mods=, frames=)");
        }
        s.mouse = s.from;  // hover frame
        return true;
      }
      if (s.phase == 1) {
        s.buttons[s.button] = true;  // press at the start point
        return true;
      }
      const int k = s.phase - 1;  // 1..drag_frames: moving
      if (k <= s.drag_frames) {
        const float t = static_cast<float>(k) / static_cast<float>(s.drag_frames);
        s.mouse = ImVec2(s.from.x + t * (s.to.x - s.from.x), s.from.y + t * (s.to.y - s.from.y));
        return true;
      }
      if (k == s.drag_frames + 1) {
        s.buttons[s.button] = false;  // release at the end point
        return true;
      }
      s.mods = {};
    } else if (v == "key") {
      // key COMBO...: each COMBO is [mods+]KEY, pressed for one frame and released for one.
      if (first) {
        s.key_presses.clear();
        for (const std::string& combo : w) {
          const size_t plus = combo.rfind('+');
          const std::string key =
              plus == std::string::npos || plus + 1 == combo.size() ? combo : combo.substr(plus + 1);
          ScriptModifiers m;
          if (plus != std::string::npos && plus + 1 < combo.size() &&
              !parse_script_modifiers(combo.substr(0, plus), m))
            return fail(step, "bad modifiers in '" + combo + "' (ctrl, shift, alt, super)");
          const int code = script_key_code(key);
          if (code < 0) return fail(step, "unknown key '" + key + "'");
          s.key_presses.push_back({m, code});
        }
        s.key_index = 0;
      }
      const size_t press = static_cast<size_t>(s.phase) / 2;
      if (press < s.key_presses.size()) {
        if (s.phase % 2 == 0) {
          s.mods = s.key_presses[press].first;
          s.keys_down = {s.key_presses[press].second};
        } else {
          s.keys_down.clear();
        }
        return true;
      }
      s.mods = {};
      s.keys_down.clear();
    } else if (v == "type") {
      if (first) {
        for (unsigned char c : w[0]) s.chars.push_back(c);
        return true;
      }
    } else if (v == "wait") {
      double n = 0;
      if (!parse_script_number(w[0], n) || n < 0) return fail(step, "bad frame count '" + w[0] + "'");
      if (s.phase < static_cast<int>(n)) return true;
    } else if (v == "wait_job") {
      double limit = 600;
      if (!w.empty() && !parse_script_number(w[0], limit)) return fail(step, "bad seconds '" + w[0] + "'");
      if (ws.job.running() || ws.job.finished()) {
        if (step_seconds > limit) return fail(step, "the background job is still running");
        return true;
      }
    } else if (v == "wait_until") {
      // wait_until NAME OP VALUE [tol=T] [seconds=S]
      std::vector<std::string> cond = w;
      double limit = 60;
      if (!cond.empty() && cond.back().rfind("seconds=", 0) == 0) {
        if (!parse_script_number(cond.back().substr(8), limit)) return fail(step, "bad seconds");
        cond.pop_back();
      }
      const std::string why = check_script_condition(cond, s.saved);
      if (!why.empty()) {
        if (step_seconds > limit)
          return fail(step, "still not true after " + std::to_string(limit) + " s: " + why);
        return true;
      }
    } else if (v == "screenshot") {
      glFinish();
      glReadBuffer(GL_BACK);
      const render::Image image = render::read_framebuffer(framebuffer_width, framebuffer_height);
      if (Status st = render::write_png(w[0], image); !st) return fail(step, st.error());
      std::fprintf(stderr, "tangible: script: saved %s (%dx%d)\n", w[0].c_str(), framebuffer_width,
                   framebuffer_height);
    } else if (v == "probe") {
      nlohmann::ordered_json j;
      j["frame"] = s.frame;
      j["line"] = step.line;
      nlohmann::ordered_json values = nlohmann::ordered_json::object();
      for (const auto& [name, value] : script_registry().values()) values[name] = script_value_json(value);
      j["values"] = values;
      nlohmann::ordered_json points = nlohmann::ordered_json::object();
      for (const auto& [name, p] : script_registry().points()) points[name] = {p.x, p.y};
      j["points"] = points;
      nlohmann::ordered_json actions = nlohmann::ordered_json::array();
      for (const auto& entry : script_registry().actions()) actions.push_back(entry.first);
      j["actions"] = actions;
      nlohmann::ordered_json widgets = nlohmann::ordered_json::object();
      for (const auto& [name, info] : s.widgets_seen) widgets[name] = info;
      j["widgets"] = widgets;
      nlohmann::ordered_json saved = nlohmann::ordered_json::object();
      for (const auto& [name, value] : s.saved) saved[name] = script_value_json(value);
      j["saved"] = saved;
      std::ofstream out(w[0]);
      out << j.dump(1) << "\n";
      if (!out) return fail(step, "cannot write " + w[0]);
    } else if (v == "expect") {
      const std::string why = check_script_condition(w, s.saved);
      if (!why.empty()) return fail(step, "expect failed: " + why);
    } else if (v == "save") {
      if (w[1] != "as") return fail(step, "want: save NAME as KEY");
      ScriptValue value;
      if (!lookup_script_value(w[0], s.saved, value, error)) return fail(step, error);
      s.saved[w[2]] = value;
    } else if (v == "action") {
      const auto& actions = script_registry().actions();
      const auto it = actions.find(w[0]);
      if (it == actions.end()) {
        std::string known;
        for (const auto& entry : actions) known += " " + entry.first;
        return fail(step, "no action named '" + w[0] + "' (registered:" + known + ")");
      }
      if (first) {
        const std::string why = it->second(ScriptArgs(w.begin() + 1, w.end()));
        if (!why.empty()) return fail(step, "action " + w[0] + ": " + why);
        return true;  // one frame, so that the next step reads what the panels publish after the action
      }
    } else if (v == "echo") {
      std::string line;
      for (const std::string& word : w) {
        ScriptValue value;
        std::string ignored;
        if (!word.empty() && word[0] == '=' && lookup_script_value(word.substr(1), s.saved, value, ignored))
          line += script_value_text(value) + " ";
        else
          line += word + " ";
      }
      std::fprintf(stderr, "tangible: script: %s\n", line.c_str());
    } else if (v == "timeout") {
      if (!parse_script_number(w[0], s.timeout_seconds)) return fail(step, "bad seconds '" + w[0] + "'");
    }
    ++s.step;
    s.started = false;
  }
  std::fprintf(stderr, "tangible: script %s: all %zu actions done (%d frames)\n", file_.c_str(),
               steps_.size(), s.frame);
  return false;
}

}  // namespace tangible::app
