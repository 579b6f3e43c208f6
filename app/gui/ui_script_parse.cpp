// The scripted input's language (ui_script.h): a script file to steps, one line at a time.
#include <algorithm>
#include <cctype>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "app/gui/ui_script.h"
#include "app/gui/ui_script_state.h"

namespace tangible::app {

Result<std::vector<std::string>> split_script_line(const std::string& line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size() || line[i] == '#') break;
    std::string word;
    if (line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '\\' && i + 1 < line.size()) {
          word += line[i + 1];
          i += 2;
        } else if (line[i] == '"') {
          closed = true;
          ++i;
          break;
        } else {
          word += line[i++];
        }
      }
      if (!closed) return Error("unclosed quote");
    } else {
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) word += line[i++];
    }
    words.push_back(std::move(word));
  }
  return words;
}


Result<std::vector<ScriptStep>> parse_script(const std::string& text, const std::string& file) {
  std::vector<ScriptStep> steps;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    auto words = split_script_line(line);
    if (!words) return Error(file + ":" + std::to_string(number) + ": " + words.error());
    if (words->empty()) continue;
    ScriptStep step;
    step.line = number;
    step.verb = words->front();
    step.words.assign(words->begin() + 1, words->end());
    step.text = line;
    // The verbs' one table (ui_script_verbs.cpp): name, word counts, what it does.
    const ui_script_detail::ScriptVerb* spec = ui_script_detail::find_script_verb(step.verb);
    if (!spec)
      return Error(file + ":" + std::to_string(number) + ": unknown action '" + step.verb + "'");
    const int n = static_cast<int>(step.words.size());
    if (n < spec->min_words || (spec->max_words >= 0 && n > spec->max_words))
      return Error(file + ":" + std::to_string(number) + ": '" + step.verb + "' takes " +
                   std::to_string(spec->min_words) +
                   (spec->max_words < 0 ? " or more" : " to " + std::to_string(spec->max_words)) +
                   " words, got " + std::to_string(n));
    steps.push_back(std::move(step));
  }
  return steps;
}

}  // namespace tangible::app
