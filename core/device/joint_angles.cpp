#include "core/device/joint_angles.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace tangible {

namespace {

Eigen::Quaterniond rx(double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX())); }
Eigen::Quaterniond ry(double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY())); }
Eigen::Quaterniond rz(double t) { return Eigen::Quaterniond(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ())); }

// The value of `a` + 2 pi k closest to `ref`.
double unwrap_near(double a, double ref) { return ref + wrap_angle(a - ref); }

// Golden-section refinement of a 1-D cost around a bracketing interval.
template <class F>
double refine(F&& cost, double lo, double hi) {
  const double g = 0.6180339887498949;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = cost(x1), f2 = cost(x2);
  for (int i = 0; i < 60; ++i) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = cost(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = cost(x2);
    }
  }
  return 0.5 * (lo + hi);
}
}  // namespace

double wrap_angle(double radians) {
  double a = std::fmod(radians + std::numbers::pi, 2 * std::numbers::pi);
  if (a < 0) a += 2 * std::numbers::pi;
  return a - std::numbers::pi;
}

Eigen::Quaterniond joint_rotation(const JointAngles& a) {
  return (rx(a.twist1) * rz(a.bend_a) * ry(a.bend_b) * rx(a.twist2)).normalized();
}

JointAngles calibrate(const std::array<double, 4>& sensor, const JointCalibration& cal) {
  double v[4];
  for (int i = 0; i < 4; ++i) v[i] = wrap_angle(cal.polarity[i] * wrap_angle(sensor[i] - cal.zero[i]));
  return {v[0], v[1], v[2], v[3]};
}

std::array<double, 4> uncalibrate(const JointAngles& a, const JointCalibration& cal) {
  const double v[4] = {a.twist1, a.bend_a, a.bend_b, a.twist2};
  std::array<double, 4> s{};
  for (int i = 0; i < 4; ++i) s[i] = wrap_angle(v[i] * cal.polarity[i] + cal.zero[i]);
  return s;
}

JointAngles joint_angles_with_twist1(const Eigen::Quaterniond& r, double twist1) {
  // R e_x = Rx(t1) (cos a cos b, sin a cos b, -sin b): undo t1, read a and b off the bone direction.
  const Eigen::Matrix3d m = (rx(-twist1) * r.normalized()).toRotationMatrix();
  const Eigen::Vector3d d = m.col(0);
  JointAngles out;
  out.twist1 = twist1;
  out.bend_b = std::asin(std::clamp(-d.z(), -1.0, 1.0));
  out.bend_a = std::atan2(d.y(), d.x());
  // What is left must be a rotation about x: Rx(t2) = (Rz(a) Ry(b))^-1 Rx(-t1) R.
  const Eigen::Matrix3d rest = (rz(out.bend_a) * ry(out.bend_b)).toRotationMatrix().transpose() * m;
  out.twist2 = std::atan2(rest(2, 1), rest(1, 1));
  return out;
}

JointAngles joint_angles_from_rotation(const Eigen::Quaterniond& r, const JointAngles* previous,
                                       double bend_limit) {
  auto solve = [&](double t1) { return joint_angles_with_twist1(r, t1); };
  std::function<double(double)> cost;
  if (previous) {
    cost = [&](double t1) {
      const JointAngles a = solve(t1);
      const double d[4] = {wrap_angle(a.twist1 - previous->twist1), wrap_angle(a.bend_a - previous->bend_a),
                           wrap_angle(a.bend_b - previous->bend_b), wrap_angle(a.twist2 - previous->twist2)};
      return d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3];
    };
  } else {
    cost = [&](double t1) {
      const JointAngles a = solve(t1);
      const double over =
          std::max(0.0, std::abs(a.bend_a) - bend_limit) + std::max(0.0, std::abs(a.bend_b) - bend_limit);
      const double split = wrap_angle(a.twist1 - a.twist2);
      const double w1 = wrap_angle(a.twist1), w2 = wrap_angle(a.twist2);
      // Tie-breaks: small bends, then the smaller of the equal splits (t and t + pi both split evenly).
      return 100.0 * over * over + split * split + 1e-3 * (a.bend_a * a.bend_a + a.bend_b * a.bend_b) +
             1e-4 * (w1 * w1 + w2 * w2);
    };
  }
  // Coarse scan over twist1 (the cost is not convex), then refine around the best sample.
  const int steps = 720;
  const double h = 2 * std::numbers::pi / steps;
  double best_t = -std::numbers::pi, best_c = cost(-std::numbers::pi);
  for (int i = 1; i < steps; ++i) {
    const double t = -std::numbers::pi + i * h;
    const double c = cost(t);
    if (c < best_c) best_c = c, best_t = t;
  }
  JointAngles out = solve(refine(cost, best_t - h, best_t + h));
  out.twist1 = wrap_angle(out.twist1);
  out.twist2 = wrap_angle(out.twist2);
  if (previous) {
    out.twist1 = unwrap_near(out.twist1, previous->twist1);
    out.twist2 = unwrap_near(out.twist2, previous->twist2);
  }
  return out;
}

}  // namespace tangible
