#include "app/rig_and_plan.h"

#include "app/rig_with_poses.h"
#include "io/gltf_import.h"
#include "io/plan_json.h"

namespace tangible::app {

Result<RigAndPlan> load_rig_and_plan(const std::string& rig_path, const std::string& plan_path,
                                     const std::string& poses, const char* command) {
  io::ImportOptions import_options;
  import_options.load_mesh = false;
  Result<Rig> rig = load_rig_with_poses(rig_path, poses, command, import_options);
  if (!rig) return Error{rig.error()};
  Result<Plan> plan = io::read_plan(plan_path);
  if (!plan) return Error{plan.error()};
  return RigAndPlan{std::move(rig.value()), std::move(plan.value())};
}

}  // namespace tangible::app
