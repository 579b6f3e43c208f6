// take_sample_times: the ".samples.json" file beside a take recorded through the plan's sample poses: where
// each sample pose is in the take, so that a checker can compare the take with the plan there.
//   {"take": NAME, "seconds_per_sample": T,
//    "samples": [{"sample": i, "take_time": s, "clip": NAME, "clip_time": s}, ...]}
#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible::io {

struct TakeSampleTime {
  int sample = 0;          // index into the plan's samples
  double take_time = 0.0;  // seconds from the take's start
  std::string clip;        // the sample's source clip
  double clip_time = 0.0;  // seconds into that clip
};

// Errors name the file.
Status write_take_sample_times(const std::string& path, const std::string& take, double seconds_per_sample,
                               const std::vector<TakeSampleTime>& samples);

}  // namespace tangible::io
