#include "io/project_calibration.h"

#include "io/calibration_json.h"

namespace tangible::io {

Result<DeviceCalibration> project_calibration(const Project& project, const std::string& where) {
  if (project.calibration_json.empty() || project.calibration_json == "null") return DeviceCalibration{};
  return parse_calibration(project.calibration_json, where + ": calibration");
}

void set_project_calibration(Project& project, const DeviceCalibration& calibration) {
  project.calibration_json = calibration.parts.empty() ? "null" : calibration_to_json_text(calibration);
}

}  // namespace tangible::io
