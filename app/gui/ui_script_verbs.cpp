// The scripted input's verbs (ui_script_state.h): one function per verb, called once a frame while its step
// runs, and the one table of verbs (name, word counts, function) that parse_script checks lines against and
// UiScript::after_render runs. The click itself is a real mouse click at the centre of the widget's
// rectangle: hover (one frame, which also tells whether the item is disabled), press, release.
#include <cstdio>
#include <fstream>

#include "app/gui/layout_check.h"
#include "app/gui/ui_script_state.h"
#include "app/gui/workspace.h"
#include "render/gl.h"
#include "render/image_io.h"
#include "render/render_target.h"

namespace tangible::app::ui_script_detail {

namespace {

// Finds the widget `ref` (one frame per candidate id scope), scrolls it into view, then hovers it for one
// frame. Returns 0 while looking, 1 when found and hovered, -1 when not found (c.error set).
int locate_widget(VerbContext& c, const std::string& ref) {
  UiScript::State& s = c.s;
  if (c.first) {
    s.widget_ref = ref;
    s.candidates = script_widget_candidates(ref);
    s.candidate = 0;
    s.scroll_tries = 0;
    s.found = {};
    s.info = ScriptWidgetInfo{};
    s.probing = !s.candidates.empty();
    if (!s.probing) {
      c.error = "no widget '" + ref + "' (nothing on screen to look in)";
      return -1;
    }
    return 0;
  }
  if (s.probing) {
    if (!s.info.found && s.scroll_tries > 0 && s.found.window) return 0;  // looking again after a scroll
    if (!s.info.found) {
      if (++s.candidate >= s.candidates.size()) {
        s.probing = false;
        c.error = "no widget '" + ref + "' on screen (tried " + std::to_string(s.candidates.size()) +
                  " id scopes; name a path like Window/tabbar/Tab/Label)";
        return -1;
      }
      return 0;
    }
    // Scrolled out of its window: scroll it into view and look again (a few times at most).
    ImGuiWindow* w = s.found.window;
    const ImVec2 centre = s.info.rect.GetCenter();
    if (s.scroll_tries == 0)
      s.first_outside =
          layout_item_outside(w, s.info.rect.Min.x, s.info.rect.Min.y, s.info.rect.Max.x, s.info.rect.Max.y);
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
  s.info.outside_px = s.first_outside;
  s.widgets_seen[ref] = {{"x", s.info.rect.Min.x},
                         {"y", s.info.rect.Min.y},
                         {"w", s.info.rect.GetWidth()},
                         {"h", s.info.rect.GetHeight()},
                         {"enabled", s.info.hovered && !s.info.disabled},
                         {"hoverable", s.info.hovered},
                         {"outside_px", s.info.outside_px}};
  return 1;
}

// click LABEL [left|right|middle], hover LABEL. Stages: 0 look-up frames and one hover frame; 1 pressed;
// 2 released (the click happened).
StepRun verb_click_or_hover(VerbContext& c, bool click) {
  UiScript::State& s = c.s;
  const auto& w = c.w;
  if (c.first) s.stage = 0;
  if (s.stage == 0) {
    const int r = locate_widget(c, w[0]);
    if (r < 0) return StepRun::kFail;
    if (r == 0) return StepRun::kFrame;
    if (!s.info.hovered)
      return c.fail("widget '" + w[0] + "' is covered (the mouse over its centre hovers something else)");
    if (s.info.disabled) return c.fail("widget '" + w[0] + "' is disabled");
    if (!click) return StepRun::kDone;
    s.button = 0;
    if (w.size() > 1) {
      if (w[1] == "right")
        s.button = 1;
      else if (w[1] == "middle")
        s.button = 2;
      else if (w[1] != "left")
        return c.fail("button is left, right or middle");
    }
    s.buttons[s.button] = true;
    s.stage = 1;
    return StepRun::kFrame;
  }
  if (s.stage == 1) {
    s.buttons[s.button] = false;
    s.stage = 2;
    return StepRun::kFrame;
  }
  return StepRun::kDone;
}

StepRun verb_click(VerbContext& c) { return verb_click_or_hover(c, true); }
StepRun verb_hover(VerbContext& c) { return verb_click_or_hover(c, false); }

// expect widget LABEL enabled|disabled|exists|missing|visible
StepRun verb_expect_widget(VerbContext& c) {
  const auto& w = c.w;
  if (w.size() != 3) return c.fail("want: expect widget LABEL enabled|disabled|exists|missing|visible");
  const int r = locate_widget(c, w[1]);
  if (r == 0) return StepRun::kFrame;
  const ScriptWidgetInfo& info = c.s.info;
  const std::string& want = w[2];
  if (want == "missing") {
    if (r > 0) return c.fail("widget '" + w[1] + "' is on screen");
    return StepRun::kDone;
  }
  if (r < 0) return StepRun::kFail;
  if (want == "enabled" && (!info.hovered || info.disabled))
    return c.fail("widget '" + w[1] + "' is " + (info.hovered ? "disabled" : "covered"));
  if (want == "disabled" && !info.disabled) return c.fail("widget '" + w[1] + "' is enabled");
  if (want == "visible" && info.outside_px > 0.5f)
    return c.fail("widget '" + w[1] + "' is not fully visible: " + std::to_string(info.outside_px) +
                  " px outside its window's visible area (" + std::to_string(info.rect.Min.x) + "," +
                  std::to_string(info.rect.Min.y) + " " + std::to_string(info.rect.GetWidth()) + "x" +
                  std::to_string(info.rect.GetHeight()) + ")");
  if (want != "enabled" && want != "disabled" && want != "exists" && want != "visible")
    return c.fail("unknown widget state '" + want + "'");
  return StepRun::kDone;
}

// expect NAME OP VALUE [tol=T] | expect NAME exists | expect widget ...
StepRun verb_expect(VerbContext& c) {
  if (c.w[0] == "widget") return verb_expect_widget(c);
  const std::string why = check_script_condition(c.w, c.s.saved);
  if (!why.empty()) return c.fail("expect failed: " + why);
  return StepRun::kDone;
}

// move POINT
StepRun verb_move(VerbContext& c) {
  ImVec2 p;
  if (!parse_script_point(c.w[0], nullptr, p, c.error)) return StepRun::kFail;
  c.s.mouse = p;
  return c.first ? StepRun::kFrame : StepRun::kDone;
}

// scroll POINT DY
StepRun verb_scroll(VerbContext& c) {
  ImVec2 p;
  double dy = 0;
  if (!parse_script_point(c.w[0], nullptr, p, c.error)) return StepRun::kFail;
  if (!parse_script_number(c.w[1], dy)) return c.fail("bad wheel amount '" + c.w[1] + "'");
  if (c.first) {
    c.s.mouse = p;
    return StepRun::kFrame;
  }
  if (c.s.phase == 1) {
    c.s.wheel = static_cast<float>(dy);
    return StepRun::kFrame;
  }
  return StepRun::kDone;
}

// The options of a drag after its two points: button=left|right|middle, mods=shift+ctrl, frames=N.
StepRun parse_drag_options(VerbContext& c) {
  UiScript::State& s = c.s;
  s.button = 0;
  s.drag_frames = 10;
  s.mods = {};
  for (size_t i = 2; i < c.w.size(); ++i) {
    const std::string& o = c.w[i];
    double n = 0;
    if (o == "button=right")
      s.button = 1;
    else if (o == "button=middle")
      s.button = 2;
    else if (o == "button=left")
      s.button = 0;
    else if (o.rfind("mods=", 0) == 0 && parse_script_modifiers(o.substr(5), s.mods)) {
    } else if (o.rfind("frames=", 0) == 0 && parse_script_number(o.substr(7), n) && n >= 1)
      s.drag_frames = static_cast<int>(n);
    else
      return c.fail("unknown drag option '" + o + "' (button=, mods=, frames=)");
  }
  return StepRun::kFrame;
}

// drag FROM TO [button=left|right|middle] [mods=shift+ctrl] [frames=N]
StepRun verb_drag(VerbContext& c) {
  UiScript::State& s = c.s;
  if (c.first) {
    if (!parse_script_point(c.w[0], nullptr, s.from, c.error)) return StepRun::kFail;
    if (!parse_script_point(c.w[1], &s.from, s.to, c.error)) return StepRun::kFail;
    if (parse_drag_options(c) == StepRun::kFail) return StepRun::kFail;
    s.mouse = s.from;  // hover frame
    return StepRun::kFrame;
  }
  if (s.phase == 1) {
    s.buttons[s.button] = true;  // press at the start point
    return StepRun::kFrame;
  }
  const int k = s.phase - 1;  // 1..drag_frames: moving
  if (k <= s.drag_frames) {
    const float t = static_cast<float>(k) / static_cast<float>(s.drag_frames);
    s.mouse = ImVec2(s.from.x + t * (s.to.x - s.from.x), s.from.y + t * (s.to.y - s.from.y));
    return StepRun::kFrame;
  }
  if (k == s.drag_frames + 1) {
    s.buttons[s.button] = false;  // release at the end point
    return StepRun::kFrame;
  }
  s.mods = {};
  return StepRun::kDone;
}

// key COMBO...: each COMBO is [mods+]KEY, pressed for one frame and released for one.
StepRun verb_key(VerbContext& c) {
  UiScript::State& s = c.s;
  if (c.first) {
    s.key_presses.clear();
    for (const std::string& combo : c.w) {
      const size_t plus = combo.rfind('+');
      const std::string key =
          plus == std::string::npos || plus + 1 == combo.size() ? combo : combo.substr(plus + 1);
      ScriptModifiers m;
      if (plus != std::string::npos && plus + 1 < combo.size() &&
          !parse_script_modifiers(combo.substr(0, plus), m))
        return c.fail("bad modifiers in '" + combo + "' (ctrl, shift, alt, super)");
      const int code = script_key_code(key);
      if (code < 0) return c.fail("unknown key '" + key + "'");
      s.key_presses.push_back({m, code});
    }
  }
  const size_t press = static_cast<size_t>(s.phase) / 2;
  if (press < s.key_presses.size()) {
    if (s.phase % 2 == 0) {
      s.mods = s.key_presses[press].first;
      s.keys_down = {s.key_presses[press].second};
    } else {
      s.keys_down.clear();
    }
    return StepRun::kFrame;
  }
  s.mods = {};
  s.keys_down.clear();
  return StepRun::kDone;
}

// type TEXT
StepRun verb_type(VerbContext& c) {
  if (!c.first) return StepRun::kDone;
  for (unsigned char ch : c.w[0]) c.s.chars.push_back(ch);
  return StepRun::kFrame;
}

// wait FRAMES
StepRun verb_wait(VerbContext& c) {
  double n = 0;
  if (!parse_script_number(c.w[0], n) || n < 0) return c.fail("bad frame count '" + c.w[0] + "'");
  return c.s.phase < static_cast<int>(n) ? StepRun::kFrame : StepRun::kDone;
}

// wait_job [SECONDS]: until the background job (the reduction) is over.
StepRun verb_wait_job(VerbContext& c) {
  double limit = 600;
  if (!c.w.empty() && !parse_script_number(c.w[0], limit)) return c.fail("bad seconds '" + c.w[0] + "'");
  if (!c.ws.job.running() && !c.ws.job.finished()) return StepRun::kDone;
  if (c.step_seconds > limit) return c.fail("the background job is still running");
  return StepRun::kFrame;
}

// wait_until NAME OP VALUE [tol=T] [seconds=S]
StepRun verb_wait_until(VerbContext& c) {
  std::vector<std::string> cond = c.w;
  double limit = 60;
  if (!cond.empty() && cond.back().rfind("seconds=", 0) == 0) {
    if (!parse_script_number(cond.back().substr(8), limit)) return c.fail("bad seconds");
    cond.pop_back();
  }
  const std::string why = check_script_condition(cond, c.s.saved);
  if (why.empty()) return StepRun::kDone;
  if (c.step_seconds > limit) return c.fail("still not true after " + std::to_string(limit) + " s: " + why);
  return StepRun::kFrame;
}

// screenshot FILE.png
StepRun verb_screenshot(VerbContext& c) {
  glFinish();
  glReadBuffer(GL_BACK);
  const render::Image image = render::read_framebuffer(c.framebuffer_width, c.framebuffer_height);
  if (Status st = render::write_png(c.w[0], image); !st) return c.fail(st.error());
  std::fprintf(stderr, "tangible: script: saved %s (%dx%d)\n", c.w[0].c_str(), c.framebuffer_width,
               c.framebuffer_height);
  return StepRun::kDone;
}

// probe FILE.json: every published value, point and action, the widgets seen and the saved values.
StepRun verb_probe(VerbContext& c) {
  const UiScript::State& s = c.s;
  nlohmann::ordered_json j;
  j["frame"] = s.frame;
  j["line"] = c.step.line;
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
  std::ofstream out(c.w[0]);
  out << j.dump(1) << "\n";
  if (!out) return c.fail("cannot write " + c.w[0]);
  return StepRun::kDone;
}

// save NAME as KEY
StepRun verb_save(VerbContext& c) {
  if (c.w[1] != "as") return c.fail("want: save NAME as KEY");
  ScriptValue value;
  if (!lookup_script_value(c.w[0], c.s.saved, value, c.error)) return StepRun::kFail;
  c.s.saved[c.w[2]] = value;
  return StepRun::kDone;
}

// action NAME ARGS...: a panel's registered action, then one frame so that the next step reads what the
// panels publish after it.
StepRun verb_action(VerbContext& c) {
  const auto& actions = script_registry().actions();
  const auto it = actions.find(c.w[0]);
  if (it == actions.end()) {
    std::string known;
    for (const auto& entry : actions) known += " " + entry.first;
    return c.fail("no action named '" + c.w[0] + "' (registered:" + known + ")");
  }
  if (!c.first) return StepRun::kDone;
  const std::string why = it->second(ScriptArgs(c.w.begin() + 1, c.w.end()));
  if (!why.empty()) return c.fail("action " + c.w[0] + ": " + why);
  return StepRun::kFrame;
}

// echo WORDS... (=NAME: the value)
StepRun verb_echo(VerbContext& c) {
  std::string line;
  for (const std::string& word : c.w) {
    ScriptValue value;
    std::string ignored;
    if (!word.empty() && word[0] == '=' && lookup_script_value(word.substr(1), c.s.saved, value, ignored))
      line += script_value_text(value) + " ";
    else
      line += word + " ";
  }
  std::fprintf(stderr, "tangible: script: %s\n", line.c_str());
  return StepRun::kDone;
}

// idle SECONDS: no input and no step pending for that long, so that the window paces its frames as without
// a script (frame_pacing.h: waiting for events when nothing moves). Then publishes idle.frames (frames drawn
// meanwhile) and idle.seconds.
StepRun verb_idle(VerbContext& c) {
  double seconds = 0;
  if (!parse_script_number(c.w[0], seconds) || seconds < 0) return c.fail("bad seconds '" + c.w[0] + "'");
  if (c.first) c.s.idle_from_frame = c.s.frame;
  if (c.step_seconds < seconds) return StepRun::kFrame;
  script_registry().publish("idle.frames", static_cast<double>(c.s.frame - c.s.idle_from_frame));
  script_registry().publish("idle.seconds", c.step_seconds);
  return StepRun::kDone;
}

// real_input: from here on the script injects no mouse or keys; the window reads the X server's (a test
// drives it with xdotool, e.g. after a `probe` told it where a widget is).
StepRun verb_real_input(VerbContext& c) {
  c.s.real_input = true;
  c.s.buttons[0] = c.s.buttons[1] = c.s.buttons[2] = false;
  c.s.keys_down.clear();
  return StepRun::kDone;
}

// timeout SECONDS: of the whole script.
StepRun verb_timeout(VerbContext& c) {
  if (!parse_script_number(c.w[0], c.s.timeout_seconds)) return c.fail("bad seconds '" + c.w[0] + "'");
  return StepRun::kDone;
}

}  // namespace

const std::vector<ScriptVerb>& script_verbs() {
  static const std::vector<ScriptVerb> kVerbs = {
      {"click", 1, 2, verb_click},
      {"hover", 1, 1, verb_hover},
      {"drag", 2, 5, verb_drag},
      {"move", 1, 1, verb_move},
      {"scroll", 2, 2, verb_scroll},
      {"key", 1, -1, verb_key},
      {"type", 1, 1, verb_type},
      {"wait", 1, 1, verb_wait},
      {"wait_job", 0, 1, verb_wait_job},
      {"wait_until", 3, 5, verb_wait_until},
      {"screenshot", 1, 1, verb_screenshot},
      {"probe", 1, 1, verb_probe},
      {"expect", 2, 4, verb_expect},
      {"save", 3, 3, verb_save},
      {"action", 1, -1, verb_action},
      {"echo", 0, -1, verb_echo},
      {"timeout", 1, 1, verb_timeout},
      {"idle", 1, 1, verb_idle},
      {"real_input", 0, 0, verb_real_input},
  };
  return kVerbs;
}

const ScriptVerb* find_script_verb(const std::string& name) {
  for (const ScriptVerb& v : script_verbs())
    if (name == v.name) return &v;
  return nullptr;
}

}  // namespace tangible::app::ui_script_detail
