#include "core/humanoid/readable_bone_names.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/humanoid/humanoid_recognition.h"
#include "core/rig/forward_kinematics.h"

namespace tangible {
namespace {

// "leftUpperLeg" -> "left upper leg".
std::string spaced_words(std::string_view camel) {
  std::string out;
  for (char c : camel) {
    if (std::isupper(static_cast<unsigned char>(c))) {
      if (!out.empty()) out += ' ';
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out;
}

std::string ordinal(int n) {
  const int tens = n % 100;
  const char* suffix = (tens >= 11 && tens <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

}  // namespace

bool meaningless_bone_name(std::string_view name) {
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  size_t i = 0;
  for (const char* word : {"node", "joint", "bone", "mesh", "object", "armature", "transform"}) {
    const std::string_view w(word);
    if (lower.compare(0, w.size(), w) == 0) {
      i = w.size();
      break;
    }
  }
  while (i < lower.size() && (lower[i] == '_' || lower[i] == '.' || lower[i] == '-' || lower[i] == ' ')) ++i;
  if (i == lower.size()) return i == 0 || lower.empty();  // "" is meaningless; a bare word ("bone") is kept
  for (size_t k = i; k < lower.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(lower[k]))) return false;
  return true;
}

std::vector<std::string> readable_bone_names(const Skeleton& sk) {
  const int n = sk.joint_count();
  std::vector<std::string> out(sk.names.begin(), sk.names.end());
  out.resize(n);
  bool any = false;
  for (int j = 0; j < n; ++j) any = any || meaningless_bone_name(out[j]);
  // Without a whole bind pose (a skeleton made by hand) there is no place to tell: the names stay.
  const bool whole = static_cast<int>(sk.names.size()) == n && static_cast<int>(sk.bind_local.size()) == n &&
                     static_cast<int>(sk.root_parent_world.size()) == n;
  if (!any || !whole) return out;

  std::vector<std::string> label(n);  // what each bone is called when something refers to it
  const HumanoidMap map = recognize_humanoid(sk);
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const int j = map.joints[b];
    if (j >= 0 && j < n) label[j] = spaced_words(human_bone_name(static_cast<HumanBone>(b)));
  }
  for (int j = 0; j < n; ++j)
    if (label[j].empty() && !meaningless_bone_name(sk.names[j])) label[j] = sk.names[j];

  Matrix4dVector world;
  forward_kinematics(sk, bind_pose(sk), world);
  const auto position = [&](int j) { return Eigen::Vector3d(world[j].block<3, 1>(0, 3)); };
  const std::vector<std::vector<int>> children = sk.children();
  Eigen::Vector3d lo = position(0), hi = position(0);
  for (int j = 0; j < n; ++j) lo = lo.cwiseMin(position(j)), hi = hi.cwiseMax(position(j));
  const double size = std::max((hi - lo).norm(), 1e-9);
  // The body's middle across (x): the hips when known, else the middle of the joints' box.
  const int hips = map.joint(HumanBone::kHips);
  const double middle_x = hips >= 0 ? position(hips).x() : 0.5 * (lo.x() + hi.x());
  // The deepest bone below j (the tip of its limb), by bind distance.
  std::vector<int> tip(n);
  for (int j = n - 1; j >= 0; --j) {
    tip[j] = j;
    double best = -1.0;
    for (int c : children[j]) {
      const double d = (position(tip[c]) - position(j)).norm();
      if (d > best) best = d, tip[j] = tip[c];
    }
  }
  for (int j = 0; j < n; ++j) {
    if (!meaningless_bone_name(sk.names[j])) continue;
    if (!label[j].empty()) {
      out[j] = label[j];
      continue;
    }
    // Up to the nearest branching bone (two or more children) or a named one; the limb starts below it.
    int first = j, count = 1;
    int branch = sk.parents[j];
    while (branch >= 0 && children[branch].size() < 2 && label[branch].empty()) {
      first = branch;
      branch = sk.parents[branch];
      ++count;
    }
    if (branch < 0) {
      out[j] = count == 1 ? "the root" : ordinal(count) + " bone from the root";
      continue;
    }
    const Eigen::Vector3d from = position(branch);
    const Eigen::Vector3d dir = position(tip[first]) - from;
    // Across the body (glTF characters face +Z: their left is +X), against the body's width.
    const double x = 0.5 * (position(first).x() + position(tip[first]).x()) - middle_x;
    const double width = std::max(hi.x() - lo.x(), 1e-9 * size);
    const std::string side = x > 0.05 * width ? "left " : x < -0.05 * width ? "right " : "";
    std::string kind = "chain";
    if (dir.norm() > 1e-9 * size) {
      const Eigen::Vector3d d = dir.normalized();
      const double ax = std::abs(d.x()), ay = std::abs(d.y()), az = std::abs(d.z());
      if (ay >= ax && ay >= az) kind = d.y() < 0 ? "leg" : side.empty() ? "neck" : "arm";
      else if (ax >= az) kind = "arm";
      else kind = d.z() < 0 ? "tail" : side.empty() ? "snout" : "front limb";
    }
    const std::string& from_name = label[branch].empty() ? out[branch] : label[branch];  // parents come first
    out[j] = side + kind + ", " + ordinal(count) + " from " + from_name;
  }
  return out;
}

}  // namespace tangible
