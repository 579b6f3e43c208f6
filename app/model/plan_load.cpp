#include "app/model/plan_load.h"

#include <filesystem>

#include "io/plan_json.h"

namespace tangible::app {

Result<LoadedPlan> load_plan_for(const Rig& rig, const std::string& plan_file) {
  auto p = io::read_plan(plan_file);
  if (!p) return Error{p.error()};
  for (const PlanPart& part : p->parts)
    if (part.joint >= rig.skeleton.joint_count())
      return Error{plan_file + ": the plan names joints this character does not have"};
  LoadedPlan out{std::move(p.value()), {}};
  out.report.message = "plan " + std::filesystem::path(plan_file).filename().string();
  out.report.warnings = out.plan.warnings;
  return out;
}

}  // namespace tangible::app
