#include "io/motion_file.h"

#include <algorithm>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

namespace tangible::io {

Result<JointAngleKeys> read_motion_file(const std::string& path, int joint_parts) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open"};
  JointAngleKeys m;
  std::string line;
  constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    std::vector<double> v;
    for (double x; ls >> x;) v.push_back(x);
    if (!ls.eof()) return Error{path + ":" + std::to_string(lineno) + ": not a number"};
    if (v.empty()) continue;
    if (static_cast<int>(v.size()) != 1 + 4 * joint_parts)
      return Error{path + ":" + std::to_string(lineno) + ": " + std::to_string(v.size()) +
                   " values, expected 1 + 4 x " + std::to_string(joint_parts) + " joints"};
    if (!m.times.empty() && v[0] <= m.times.back())
      return Error{path + ":" + std::to_string(lineno) + ": time " + std::to_string(v[0]) +
                   " does not increase"};
    std::vector<JointAngles> pose(joint_parts);
    for (int j = 0; j < joint_parts; ++j)
      pose[j] = {v[1 + 4 * j] * kRadiansPerDegree, v[2 + 4 * j] * kRadiansPerDegree,
                 v[3 + 4 * j] * kRadiansPerDegree, v[4 + 4 * j] * kRadiansPerDegree};
    m.times.push_back(v[0]);
    m.poses.push_back(std::move(pose));
  }
  if (m.poses.empty()) return Error{path + ": no poses"};
  const double t0 = m.times.front();
  for (double& t : m.times) t -= t0;
  if (m.poses.size() == 1) {
    m.times.push_back(1.0);
    m.poses.push_back(m.poses.front());
  }
  return m;
}

}  // namespace tangible::io
