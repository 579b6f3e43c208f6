#include "core/rig/skeleton.h"

namespace tangible {

int Skeleton::find_name(const std::string& name) const {
  for (int i = 0; i < joint_count(); ++i)
    if (names[i] == name) return i;
  return -1;
}

std::vector<int> Skeleton::roots() const {
  std::vector<int> out;
  for (int i = 0; i < joint_count(); ++i)
    if (parents[i] < 0) out.push_back(i);
  return out;
}

std::vector<std::vector<int>> Skeleton::children() const {
  std::vector<std::vector<int>> out(parents.size());
  for (int i = 0; i < joint_count(); ++i)
    if (parents[i] >= 0) out[parents[i]].push_back(i);
  return out;
}

}  // namespace tangible
