// Report: what an action of the application model (app/model/) did, for the user: one line for the window's
// status line or a command's stderr, and the warnings the library recorded on the way (a plan whose rig
// checksum is not the character's, a repaired source file). A failed action is an Error instead
// (ActionResult), whose message names the file and element.
#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible::app {

struct Report {
  std::string message;                // "exported 2 take(s), 120 of 120 keys to .../dragon-takes.glb"
  std::vector<std::string> warnings;  // each names its file: "dragon.plan.json: rig.sha256: ..."
  // The message followed by the warnings: "opened project x; warning: ...; warning: ...".
  std::string line() const {
    std::string out = message;
    for (const std::string& w : warnings) out += (out.empty() ? "warning: " : "; warning: ") + w;
    return out;
  }
};

using ActionResult = Result<Report>;

// The line an action leaves on the status line: the report's, or "failed: <error>".
inline std::string outcome_line(const ActionResult& r) { return r.ok() ? r->line() : r.error(); }

}  // namespace tangible::app
