// PoseSpaceMeasure: what a choice of pose-space configuration is measured with (pose_space_choice.h), for
// all samples of a plan: the true sample poses, the position-error model of interp-eval, and the candidate
// values of every joint. Made once by pose_space_samples() (options.measure) and shared read-only by every
// subset of the samples (PoseSpaceSamples::measure_index says which of its samples a subset holds).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/reduction/pose_error.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

// One set of candidate values of the joints interpolation may fill (PoseSpaceSampleOptions' values and
// fill set, docs/pose-space.md).
struct PoseSpaceValueSource {
  std::string name;              // "refit:leaves", "refit:all", "sample"
  std::vector<uint8_t> defined;  // #J 1 = the source gives this joint a value (never a controlled joint)
  std::vector<std::vector<Eigen::Quaterniond>> values;  // #S0 x #J local rotations (rest where not defined)
};

struct PoseSpaceMeasure {
  Skeleton skeleton;
  ErrorModel model;  // the position error (pose_error.h: RMS over deforming joints / bind diagonal)
  bool attach_satellites = false;     // satellite roots follow their anchors (else the sample's placement)
  std::vector<Pose> poses;            // #S0 true sample poses (their translations, scales, root placement)
  std::vector<Matrix4dVector> truth;  // #S0 x #J world matrices of the true poses
  std::vector<uint8_t> leaf;  // #J not controlled and no controlled joint below (the fill set "leaves")
  std::vector<PoseSpaceValueSource> sources;  // in the order above

  int sample_count() const { return static_cast<int>(poses.size()); }
};

}  // namespace tangible
