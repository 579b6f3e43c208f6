// The side panel's tabs by name: one enum and one table (side_panel.cpp) of label, --tab option word, draw
// function and when the tab is offered. Everything that picks a tab (--tab, --auto-reduce, a button that
// leads to another tab, a morph-only character opening on Blend shapes) names it here.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tangible::app {

enum class Tab { kInspect, kKit, kReduce, kInstructions, kLive, kPose, kBlendShapes };

// The --tab option's words, in tab order: "inspect", "kit", ..., "blend".
std::vector<std::string> tab_option_words();
// The tab of a --tab word; nullopt when there is none.
std::optional<Tab> tab_from_option(const std::string& word);

}  // namespace tangible::app
