#include "core/device/calibration_distance.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace tangible {

namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;
const char* const kAngleNames[4] = {"twist1", "bend a", "bend b", "twist2"};

}  // namespace

CalibrationDistance calibration_distance(const DeviceCalibration& current,
                                         const std::vector<SensorReading>& readings) {
  CalibrationDistance d;
  for (const SensorReading& r : readings) {
    const JointAngles a = calibrated_angles(current, r.id, r.sensor);
    const double v[4] = {a.twist1, a.bend_a, a.bend_b, a.twist2};
    for (int i = 0; i < 4; ++i) {
      const double e = std::isfinite(r.sensor[i]) && std::isfinite(v[i]) ? std::abs(v[i])
                                                                           : std::numeric_limits<double>::infinity();
      if (d.angle < 0 || e > d.worst) {
        d.worst = e;
        d.part = r.id;
        d.angle = i;
      }
    }
  }
  return d;
}

std::string calibration_distance_message(const CalibrationDistance& d, const std::string& label,
                                         double threshold) {
  if (d.angle < 0) return "no joint part reads angles: nothing to calibrate";
  char id[16];
  std::snprintf(id, sizeof id, "%08x", d.part);
  char text[256];
  std::snprintf(text, sizeof text,
                "part %s %s reads %.1f degrees from straight (more than %.0f): calibrate anyway? Every pose "
                "after it would be off by that much",
                label.empty() ? id : label.c_str(), kAngleNames[d.angle], d.worst * kDegrees, threshold * kDegrees);
  return text;
}

std::string calibration_summary(const DeviceCalibration& calibration) {
  if (calibration.parts.empty()) return "not calibrated";
  double largest = 0.0;
  for (const auto& [id, c] : calibration.parts)
    for (double z : c.zero) largest = std::max(largest, std::abs(wrap_angle(z)));
  char text[160];
  std::snprintf(text, sizeof text, "%zu joint%s calibrated: zero offsets up to %.1f degrees from the sensors' own zero",
                calibration.parts.size(), calibration.parts.size() == 1 ? "" : "s", largest * kDegrees);
  return text;
}

}  // namespace tangible
