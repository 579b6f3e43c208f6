#include "core/device/calibration.h"

#include <cmath>

namespace tangible {

Status calibrate_straight(DeviceCalibration& calibration, const std::vector<SensorReading>& readings) {
  for (const SensorReading& r : readings) {
    if (r.id == 0) return Error{"calibration: part id 0 is not a part"};
    for (double a : r.sensor)
      if (!std::isfinite(a))
        return Error{"calibration: part " + std::to_string(r.id) + " reads a non-finite angle"};
  }
  for (const SensorReading& r : readings) {
    JointCalibration& c = calibration.parts[r.id];
    for (int i = 0; i < 4; ++i) c.zero[i] = wrap_angle(r.sensor[i]);
  }
  return {};
}

const JointCalibration& calibration_of(const DeviceCalibration& calibration, uint32_t id) {
  static const JointCalibration identity;
  auto it = calibration.parts.find(id);
  return it == calibration.parts.end() ? identity : it->second;
}

JointAngles calibrated_angles(const DeviceCalibration& calibration, uint32_t id,
                              const std::array<double, 4>& sensor) {
  return calibrate(sensor, calibration_of(calibration, id));
}

}  // namespace tangible
