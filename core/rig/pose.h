// Pose: one local transform per joint of a Skeleton (same indexing; frames as in skeleton.h).
#pragma once

#include <string>
#include <vector>

#include "core/rig/transform.h"

namespace tangible {

struct Pose {
  std::vector<Trs> local;  // #J local transforms
  // #M morph-target weights in channel order (morph_targets.h), or empty: every channel at its default.
  std::vector<float> weights{};
};

// A sample pose: a keyframe of a clip, used by the reduction and by pose-space interpolation.
struct SamplePose {
  int clip = -1;      // index into Rig::clips
  double time = 0.0;  // seconds
  Pose pose;
};

}  // namespace tangible
