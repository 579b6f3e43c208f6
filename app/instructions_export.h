// instructions_export: writes the assembly instructions of a plan into a folder: overview.png (the device
// beside the character), step-NN.png (one per physical part) and index.html (the booklet). Used by
// `tangible instructions` and by the app's Export button. Needs a current GL 3.3 core context (the
// window's, or an OffscreenContext).
#pragma once

#include <string>

#include "core/device/assembly_steps.h"
#include "core/device/plan.h"
#include "core/common/result.h"
#include "core/rig/rig.h"

namespace tangible::app {

struct InstructionsExportOptions {
  int width = 1024, height = 768;  // pixels of every picture
  int samples = 4;                 // multisampling of the pictures
  float yaw = 0.7f, pitch = 0.4f;  // first step camera direction tried (radians, render::OrbitCamera)
};

struct InstructionsExportReport {
  int steps = 0;
  int images = 0;  // PNGs written (steps + overview)
  std::string index_path;
  AssemblyInstructions instructions;
};

// `rig` may be null (no character in the overview, no bone names). `rig_name` names the character in the
// booklet title. Creates `out_dir` when missing.
Result<InstructionsExportReport> export_instructions(const Plan& plan, const Rig* rig, const std::string& rig_name,
                                                     const std::string& out_dir,
                                                     const InstructionsExportOptions& options = {});

// Where the rig of a plan file is: plan.rig_path as written, else relative to the plan's folder.
std::string resolve_plan_rig(const Plan& plan, const std::string& plan_path);

}  // namespace tangible::app
