// project_calibration: the device calibration stored in a project (Project::calibration_json), typed. The
// window's Calibrate stores it with set_project_calibration, "Reset calibration" stores an empty one (the
// project then says null), and opening a project reads it back with project_calibration.
#pragma once

#include <string>

#include "core/device/calibration.h"
#include "core/common/result.h"
#include "io/project_json.h"

namespace tangible::io {

// The calibration of `project` (empty when it has none). `where` names the project file in messages.
Result<DeviceCalibration> project_calibration(const Project& project, const std::string& where);

// Stores `calibration` in `project` (empty: none, written as null).
void set_project_calibration(Project& project, const DeviceCalibration& calibration);

}  // namespace tangible::io
