// transform.h's rotation maps: the logarithm of a unit quaternion inverts rotation_exp, takes the shorter
// way for q and -q, and stays finite at the identity and at a half turn.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/rig/transform.h"

using namespace tangible;

TEST_CASE("rotation_log: identity, sign and half turn", "[transform]") {
  CHECK(rotation_log(Eigen::Quaterniond::Identity()).norm() == 0.0);
  // q and -q are the same rotation: the same vector.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  Eigen::Quaterniond minus = q;
  minus.coeffs() = -minus.coeffs();
  CHECK((rotation_log(q) - rotation_log(minus)).norm() < 1e-12);
  // A half turn about x: length pi.
  const Eigen::Quaterniond half(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  CHECK(std::abs(rotation_log(half).norm() - std::numbers::pi) < 1e-9);
  CHECK(rotation_log(half).allFinite());
}

TEST_CASE("rotation_log inverts rotation_exp over angles up to pi", "[transform]") {
  for (double angle : {1e-9, 1e-4, 0.3, 1.5, 3.0}) {
    const Eigen::Vector3d w = angle * Eigen::Vector3d(-0.2, 0.9, 0.4).normalized();
    const Eigen::Quaterniond q(rotation_exp(w));
    CHECK((rotation_log(q) - w).norm() < 1e-9);
  }
}
