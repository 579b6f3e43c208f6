// load_rig_and_plan: the character (skeleton and clips, no mesh) and a plan made for it, as the evaluation
// commands (interp-eval, pose-eval) read them. Errors name the file (the importer's and reader's messages).
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/rig/rig.h"

namespace tangible::app {

struct RigAndPlan {
  Rig rig;
  Plan plan;
};

// `poses`: the --poses SOURCE of app/rig_with_poses.h ("" = the file's clips, or the library for a clip-less
// humanoid).
Result<RigAndPlan> load_rig_and_plan(const std::string& rig_path, const std::string& plan_path,
                                     const std::string& poses = "", const char* command = "");

}  // namespace tangible::app
