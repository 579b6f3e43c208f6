// DeviceCalibration: the zero offsets (and polarities) of every joint part, by part id, as stored in the
// project. "Hold the device straight and press Calibrate": calibrate_straight takes the current sensor
// readings as the zero of every joint, so that the straight device reads all-zero angles (R = identity,
// core/device/joint_angles.h). Serialised by io/calibration_json.h.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "core/device/joint_angles.h"
#include "core/common/result.h"

namespace tangible {

struct DeviceCalibration {
  std::map<uint32_t, JointCalibration> parts;  // by physical part id; parts not listed are uncalibrated
};

// Current sensor readings of one joint part: id and radians as decoded (twist1, bend a, bend b, twist2).
struct SensorReading {
  uint32_t id = 0;
  std::array<double, 4> sensor{};
};

// Sets the zero of every listed joint to its current reading (polarity kept, default +1). Errors: an id of
// 0, a non-finite angle (nothing is changed then).
Status calibrate_straight(DeviceCalibration& calibration, const std::vector<SensorReading>& readings);

// The calibration of part `id` (identity when absent).
const JointCalibration& calibration_of(const DeviceCalibration& calibration, uint32_t id);

// Model angles of part `id` from its sensor readings (radians, each wrapped to [-pi, pi)).
JointAngles calibrated_angles(const DeviceCalibration& calibration, uint32_t id,
                              const std::array<double, 4>& sensor);

}  // namespace tangible
