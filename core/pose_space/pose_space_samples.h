// pose_space_samples: the data a pose interpolator is built from (PoseSpaceSamples), and its making from a
// device plan and the rig's sample poses. A plan sample is matched to the rig sample with the same clip and
// time; its key is the device pose the plan fitted for it, retargeted to the driven bones
// (core/device/retarget.h), and its value is per `options` below.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/device/retarget.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct PoseSpaceMeasure;  // core/pose_space/pose_space_measure.h

// What an interpolator is built from (editable data; pose_space_samples() below makes it from a plan).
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
  // Optional: what the "auto" interpolator measures its choice with (pose_space_measure.h, shared and
  // read-only; made by pose_space_samples() with options.measure), and measure_index #S: sample s is
  // sample measure_index[s] of it. without_sample() drops the left-out sample from measure_index too, so
  // a choice made from a subset never sees the samples left out. Interpolators other than "auto" ignore it.
  std::shared_ptr<const PoseSpaceMeasure> measure;
  std::vector<int> measure_index;

  int sample_count() const { return static_cast<int>(keys.size()); }
};

// Errors: sizes that disagree (naming the sample), a controlled joint out of range or repeated,
// non-finite or zero quaternions. The measuring data is not looked at: only "auto" reads it (below).
Status validate(const PoseSpaceSamples& samples);
// validate(), and measuring data (if any) that fits the samples: one index per sample, inside the
// measuring data, whose sizes agree with the joints. What choose_pose_space() ("auto") requires; an
// edit of keys and values alone (as a test or tool makes) leaves the other interpolators valid.
Status validate_measure(const PoseSpaceSamples& samples);

// What an interpolated joint is given at each sample (docs/pose-space.md):
//   kSample: the true sample rotation (the paper);
//   kRefit:  the rotation that best completes the device pose: the plan fitted the device with the other
//            bones rigid, so the device's rotations already compensate for them; a Gauss-Newton fit
//            (pose_fit.h) of the filled joints with the controlled joints held at the device's rotations
//            gives values consistent with that device pose.
enum class PoseSpaceValues { kSample, kRefit };
// Which joints interpolation fills: kAll every joint the device does not drive (the paper); kLeaves
// only joints with no driven joint below them (bones between device joints stay rigid, as fitted).
enum class PoseSpaceFill { kAll, kLeaves };

struct PoseSpaceSampleOptions {
  PoseSpaceValues values = PoseSpaceValues::kRefit;
  PoseSpaceFill fill = PoseSpaceFill::kLeaves;
  bool attach_satellites = false;  // kRefit: satellite roots follow their anchors (pose_error.h)
  // Also make the measuring data of the "auto" interpolator (PoseSpaceSamples::measure): the true poses
  // and the candidate values refit:leaves, refit:all and sample (one more refit per sample).
  bool measure = true;
};

// Inputs:  plan, retarget (make_retarget(plan, skeleton)), skeleton, rig_samples (Rig::samples)
// Output:  #S = plan.samples.size() samples, in plan order; *rig_sample (optional) #S: the index into
//          rig_samples of each plan sample.
// Errors:  a plan sample with no rig sample of the same clip and time (|dt| <= 1e-6 s), device rotations
//          of the wrong size, sample poses with the wrong joint count.
Result<PoseSpaceSamples> pose_space_samples(const Plan& plan, const Retarget& retarget,
                                            const Skeleton& skeleton,
                                            const std::vector<SamplePose>& rig_samples,
                                            std::vector<int>* rig_sample = nullptr,
                                            const PoseSpaceSampleOptions& options = {});

// The subset of `samples` without sample `left_out` (for leave-one-out).
PoseSpaceSamples without_sample(const PoseSpaceSamples& samples, int left_out);

}  // namespace tangible
