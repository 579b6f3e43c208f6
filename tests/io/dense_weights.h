// A vertex's skin weights as a dense row over the skeleton's joints, for comparing two imports.
#pragma once

#include <Eigen/Core>

#include "core/rig/rig.h"

namespace tangible::test {

// Row of skeleton.joint_count() weights of vertex v (influences on the same joint summed).
inline Eigen::VectorXd dense_weights(const Rig& rig, int v) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.skeleton.joint_count());
  for (int k = 0; k < kMaxInfluences; ++k) w[rig.mesh.joints(v, k)] += rig.mesh.weights(v, k);
  return w;
}

}  // namespace tangible::test
