#include "core/pose_space/pose_space_idw.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tangible {

Status PoseSpaceIdw::build(const PoseSpaceSamples& samples) {
  if (neighbours_ < 1) return Error{"idw: the number of neighbours must be >= 1"};
  Result<RotationBlend> blend = make_rotation_blend(samples);
  if (!blend) return Error{blend.error()};
  blend_ = std::move(*blend);
  controlled_count_ = static_cast<int>(samples.controlled.size());
  keys_.clear();
  for (const auto& key : samples.keys)
    for (const Eigen::Quaterniond& q : key) keys_.push_back(q.normalized());
  const int S = samples.sample_count();
  distance_.assign(S, 0.0);
  sorted_.assign(S, 0.0);
  weights_.assign(S, 0.0);
  return {};
}

void PoseSpaceIdw::query(std::span<const Eigen::Quaterniond> controlled,
                         std::span<Eigen::Quaterniond> local_out) const {
  assert(static_cast<int>(controlled.size()) == controlled_count_);
  const int S = blend_.sample_count;
  const int C = controlled_count_;
  std::fill(weights_.begin(), weights_.end(), 0.0);
  if (S == 0) {
    blend_rotations(blend_, weights_, controlled, local_out);
    return;
  }
  int exact = -1;
  for (int i = 0; i < S; ++i) {
    distance_[i] = std::sqrt(rotation_distance2(controlled, std::span(keys_).subspan(size_t(i) * C, C)));
    if (distance_[i] < 1e-12 && exact < 0) exact = i;
  }
  if (exact >= 0) {
    weights_[exact] = 1.0;
  } else if (S <= neighbours_) {
    // Fewer samples than neighbours: plain Shepard weights over all of them.
    for (int i = 0; i < S; ++i) weights_[i] = 1.0 / (distance_[i] * distance_[i]);
  } else {
    std::copy(distance_.begin(), distance_.end(), sorted_.begin());
    std::nth_element(sorted_.begin(), sorted_.begin() + neighbours_, sorted_.end());
    const double radius = sorted_[neighbours_];
    for (int i = 0; i < S; ++i) {
      const double t = std::max(0.0, radius - distance_[i]) / (radius * distance_[i]);
      weights_[i] = t * t;
    }
  }
  double sum = 0;
  for (double w : weights_) sum += w;
  if (sum > 0) {
    for (double& w : weights_) w /= sum;
  } else {
    // All k+1 nearest at the same distance: fall back to equal weights on them.
    const double radius = *std::min_element(distance_.begin(), distance_.end());
    int n = 0;
    for (int i = 0; i < S; ++i) n += distance_[i] <= radius;
    for (int i = 0; i < S; ++i) weights_[i] = distance_[i] <= radius ? 1.0 / n : 0.0;
  }
  blend_rotations(blend_, weights_, controlled, local_out);
}

}  // namespace tangible
