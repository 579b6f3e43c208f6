// Random vectors for test instances, drawn in a defined order.
//
// C++ leaves the order in which a call's arguments are evaluated unspecified (gcc evaluates them last to
// first, clang first to last), so `Eigen::Vector3d(u(rng), u(rng), u(rng))` built different instances
// with the two compilers: the sanitizer build (clang) tested other rigs than the Release build (gcc). These
// draw the last component first, as gcc did, so that the instances the tests and the documented figures
// were made on stay what they were.
#pragma once

#include <Eigen/Core>

namespace tangible::test {

template <class Distribution, class Engine>
Eigen::Matrix<typename Distribution::result_type, 3, 1> draw_vector3(Distribution& d, Engine& rng) {
  const auto z = d(rng);
  const auto y = d(rng);
  const auto x = d(rng);
  return {x, y, z};
}

template <class Distribution, class Engine>
Eigen::Matrix<typename Distribution::result_type, 2, 1> draw_vector2(Distribution& d, Engine& rng) {
  const auto y = d(rng);
  const auto x = d(rng);
  return {x, y};
}

}  // namespace tangible::test
