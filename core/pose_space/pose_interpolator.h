// PoseInterpolator: fills in the bones the device does not drive from sample poses (paper §3.2,
// "Realtime pose interpolation"). Every method has the same shape:
//   build(samples)  converts editable sample data once into compact runtime data (may allocate);
//   query(c, out)   device-reached rotations of the controlled joints -> full local rotations;
//                   allocation-free, controlled joints ALWAYS get the device's rotations unchanged.
// Methods: "rigid" (no interpolation: rest rotations), "delaunay" (the paper: PCA to 2D, Delaunay,
// barycentric blend; core/pose_space/pose_space_delaunay.h), "rbf" (radial basis functions over rotation
// distances, pose space deformation; core/pose_space/pose_space_rbf.h: "rbf" linear kernel, "rbf-cubic",
// "rbf-gaussian"), "idw" (tapered inverse-distance weights over the k nearest samples;
// core/pose_space/pose_space_idw.h). Methods by name and the measured default:
// core/pose_space/pose_interpolator_factory.h. The data an interpolator is built from:
// core/pose_space/pose_space_samples.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/pose_space/pose_space_samples.h"

namespace tangible {

class PoseInterpolator {
 public:
  virtual ~PoseInterpolator() = default;
  virtual std::string_view name() const = 0;
  // Errors: validate(samples); method-specific ones. Zero samples is allowed: the result is rigid.
  virtual Status build(const PoseSpaceSamples& samples) = 0;
  // Inputs:  controlled  #C unit local rotations of the controlled joints (PoseSpaceSamples order)
  // Output:  local_out   #J local rotations: controlled joints = `controlled`, the others interpolated
  // Not thread-safe on one object (it uses scratch made by build); no allocation.
  virtual void query(std::span<const Eigen::Quaterniond> controlled,
                     std::span<Eigen::Quaterniond> local_out) const = 0;
  // #S weights of the samples in the last query (for tools and tests; empty for "rigid").
  virtual std::span<const double> last_weights() const = 0;
};

}  // namespace tangible

// Until every includer names it: the factory used to be declared here.
#include "core/pose_space/pose_interpolator_factory.h"
