#include "core/rig/morph_targets.h"

namespace tangible {

int morph_channel_count(const std::vector<MorphGroup>& groups) {
  int n = 0;
  for (const MorphGroup& g : groups) n += static_cast<int>(g.targets.size());
  return n;
}

int first_morph_channel(const std::vector<MorphGroup>& groups, int group) {
  int n = 0;
  for (int g = 0; g < group; ++g) n += static_cast<int>(groups[g].targets.size());
  return n;
}

std::vector<float> default_morph_weights(const std::vector<MorphGroup>& groups) {
  std::vector<float> w;
  w.reserve(morph_channel_count(groups));
  for (const MorphGroup& g : groups)
    for (size_t k = 0; k < g.targets.size(); ++k) w.push_back(k < g.default_weights.size() ? g.default_weights[k] : 0.0f);
  return w;
}

}  // namespace tangible
