// PoseInterpolator: fills in the bones the device does not drive from sample poses (paper §3.2,
// "Realtime pose interpolation"). Every method has the same shape:
//   build(samples)  converts editable sample data once into compact runtime data (may allocate);
//   query(c, out)   device-reached rotations of the controlled joints -> full local rotations;
//                   allocation-free, controlled joints ALWAYS get the device's rotations unchanged.
// Methods: "rigid" (no interpolation: rest rotations), "delaunay" (the paper: PCA to 2D, Delaunay,
// barycentric blend; core/pose_space/pose_space_delaunay.h), "rbf" (radial basis functions over rotation distances,
// pose space deformation; core/pose_space/pose_space_rbf.h: "rbf" linear kernel, "rbf-cubic", "rbf-gaussian"), "idw"
// (tapered inverse-distance weights over the k nearest samples; core/pose_space/pose_space_idw.h). The default is chosen
// by measurement (docs/pose-space.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"

namespace tangible {

// What an interpolator is built from (editable data; core/pose_space/pose_space_samples.h makes it from a plan).
struct PoseSpaceSamples {
  int joint_count = 0;                   // #J
  std::vector<int> controlled;           // #C distinct joints the device drives (Retarget::bones order)
  std::vector<Eigen::Quaterniond> rest;  // #J local rotation a joint keeps without information (bind)
  // #J: 1 = interpolation fills the joint; 0 = it keeps its rest rotation (controlled joints are never
  // filled). Empty = fill every joint that is not controlled. pose_space_samples() fills only joints
  // with no controlled joint below them: the plan fitted the device with the bones between device
  // joints rigid, so changing those would undo the fit (docs/pose-space.md).
  std::vector<uint8_t> fill;
  // #S x #C: local rotation of each controlled joint that the device reaches at sample s (the key).
  std::vector<std::vector<Eigen::Quaterniond>> keys;
  // #S x #J: local rotation of every joint in the true sample pose s (the value).
  std::vector<std::vector<Eigen::Quaterniond>> values;

  int sample_count() const { return static_cast<int>(keys.size()); }
};

// Errors: sizes that disagree (naming the sample), a controlled joint out of range or repeated,
// non-finite or zero quaternions.
Status validate(const PoseSpaceSamples& samples);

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

// A method by name (pose_interpolator_methods()); nullptr for an unknown name.
std::unique_ptr<PoseInterpolator> make_pose_interpolator(std::string_view method);
std::vector<std::string> pose_interpolator_methods();
// The method the leave-one-out measurement found best (docs/pose-space.md).
std::string_view default_pose_interpolator();

}  // namespace tangible
