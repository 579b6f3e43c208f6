// The scripted input's values (ui_script_state.h): key names, modifiers, numbers, published values as text
// and JSON, point words, value look-up and the conditions of expect / wait_until.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/gui/ui_script_state.h"

namespace tangible::app::ui_script_detail {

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
static ScriptValue script_literal(const std::string& word, const std::map<std::string, ScriptValue>& saved) {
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

}  // namespace tangible::app::ui_script_detail
