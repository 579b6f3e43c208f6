// calibration_json: DeviceCalibration (core/device/calibration.h) as JSON, for the project file or on its own:
//   {"format": "tangible-calibration", "version": 1,
//    "parts": [{"id": "1a2b3c4d", "zero_degrees": [t1, a, b, t2], "polarity": [1, 1, -1, 1]}, ...]}
#pragma once

#include <string>

#include "core/device/calibration.h"
#include "core/common/result.h"

namespace tangible::io {

std::string calibration_to_json_text(const DeviceCalibration& calibration);
// `where` names the source in messages ("project.json: calibration").
Result<DeviceCalibration> parse_calibration(const std::string& text, const std::string& where);

Status write_calibration(const DeviceCalibration& calibration, const std::string& path);
Result<DeviceCalibration> read_calibration(const std::string& path);

}  // namespace tangible::io
