// calibration_distance: how far the device is from the straight pose when the user presses Calibrate, so
// that the window can ask for confirmation before it stores a zero far from straight (the straight device
// reads all-zero model angles: R = identity for every joint, core/device/joint_angles.h). Measured with
// the calibration in force: the angles the pose would show now. A device never calibrated is measured
// with the identity calibration (its sensors' own zero, how the magnets were mounted).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/device/calibration.h"

namespace tangible {

// Above this (on any angle of any joint) the window asks before calibrating: 20 degrees, in radians.
inline constexpr double kCalibrationConfirmRadians = 20.0 * 3.14159265358979323846 / 180.0;

struct CalibrationDistance {
  double worst = 0.0;  // radians: the largest |model angle| over the readings' joints and four angles
  uint32_t part = 0;   // the joint part holding it (0 when there are no readings)
  int angle = -1;      // 0 twist1, 1 bend a, 2 bend b, 3 twist2; -1 when there are no readings
  // Whether calibrating now needs a confirmation (worst > threshold, radians).
  bool far(double threshold = kCalibrationConfirmRadians) const { return worst > threshold; }
};

// The distance of `readings` (sensor radians as decoded, one per joint part) from straight under
// `current` (parts absent from it: identity). Non-finite readings count as infinitely far.
CalibrationDistance calibration_distance(const DeviceCalibration& current,
                                         const std::vector<SensorReading>& readings);

// One line for the confirmation, e.g. "part 1a2b3c4d bend a reads 34.2 degrees from straight (more than
// 20): calibrate anyway? Every pose after it would be off by that much." `label` names the part as the
// window shows it ("" = its id in hex).
std::string calibration_distance_message(const CalibrationDistance& d, const std::string& label = "",
                                         double threshold = kCalibrationConfirmRadians);

// What a calibration stores, one line for the panel after calibrating ("3 joints calibrated: zero offsets
// up to 4.1 degrees from the sensors' own zero"), or "not calibrated" when empty.
std::string calibration_summary(const DeviceCalibration& calibration);

}  // namespace tangible
