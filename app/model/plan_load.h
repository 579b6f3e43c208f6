// Loading a document's plan (a project's plan file) with what the library noticed on the way: the plan's
// warnings (io::read_plan records one when the plan's rig.sha256 is not the character file's, e.g. after a
// re-export) reach the user in the report, on the window's status line and a command's stderr.
#pragma once

#include <optional>
#include <string>

#include "app/model/report.h"
#include "core/device/plan.h"
#include "core/rig/rig.h"

namespace tangible::app {

struct LoadedPlan {
  Plan plan;
  Report report;  // "plan dragon.plan.json" and the plan's warnings
};

// Reads the plan at `plan_file` for `rig`. Errors: read_plan's, or a plan naming joints `rig` lacks.
[[nodiscard]] Result<LoadedPlan> load_plan_for(const Rig& rig, const std::string& plan_file);

}  // namespace tangible::app
