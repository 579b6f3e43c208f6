#include "io/sample_pose_source.h"

#include <filesystem>
#include <map>

#include "core/humanoid/humanoid_retarget.h"
#include "core/humanoid/pose_library.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"
#include "io/gltf_import.h"

namespace tangible::io {

namespace {

std::string file_name_of(const Rig& rig) {
  return rig.source_path.empty() ? std::string("the character")
                                 : std::filesystem::path(rig.source_path).filename().string();
}

// #J_target: the source joint of each target joint, or empty when the skeletons do not match: every target
// joint must have a namesake in the source whose parent is the namesake of its parent, the same bind
// rotation (within 2 degrees) and an offset from its parent in the same direction (within 10 degrees; the
// lengths may differ). `matched` gets the number of target joints with a namesake.
std::vector<int> joints_by_name(const Skeleton& source, const Skeleton& target, int* matched) {
  std::map<std::string, int> by_name;
  for (int j = 0; j < source.joint_count(); ++j) by_name.emplace(source.names[j], j);
  std::vector<int> out(target.joint_count(), -1);
  *matched = 0;
  for (int j = 0; j < target.joint_count(); ++j)
    if (auto it = by_name.find(target.names[j]); it != by_name.end()) {
      out[j] = it->second;
      ++*matched;
    }
  if (*matched != target.joint_count()) return {};
  const double kMaxTurn = 2.0 * 3.14159265358979 / 180.0, kMinCos = 0.98480775;  // 2 and 10 degrees
  const double ds = bind_diagonal(source), dt = bind_diagonal(target);
  for (int j = 0; j < target.joint_count(); ++j) {
    const int s = out[j], tp = target.parents[j];
    if (source.parents[s] != (tp < 0 ? -1 : out[tp])) return {};
    if (source.bind_local[s].rotation.angularDistance(target.bind_local[j].rotation) > kMaxTurn) return {};
    if (tp < 0) {  // the frames above the roots: the same orientation
      const Eigen::Quaterniond ps = decompose(source.root_parent_world[s]).rotation;
      const Eigen::Quaterniond pt = decompose(target.root_parent_world[j]).rotation;
      if (ps.angularDistance(pt) > kMaxTurn) return {};
    }
    const Eigen::Vector3d a = source.bind_local[s].translation, b = target.bind_local[j].translation;
    const bool a_zero = a.norm() <= 1e-6 * ds, b_zero = b.norm() <= 1e-6 * dt;
    if (a_zero != b_zero) return {};
    if (!a_zero && a.normalized().dot(b.normalized()) < kMinCos) return {};
  }
  return out;
}

// The other file's poses on the character by joint name: each joint takes the source joint's local
// rotation; translations stay the character's own, except the roots', whose offset from their default is
// carried over scaled by the ratio of the two skeletons' sizes.
std::vector<SamplePose> poses_by_name(const Skeleton& source, const std::vector<SamplePose>& poses,
                                      const Skeleton& target, const std::vector<int>& source_joint) {
  const double ds = bind_diagonal(source), dt = bind_diagonal(target);
  const double scale = ds > 1e-12 ? dt / ds : 1.0;
  std::vector<SamplePose> out;
  out.reserve(poses.size());
  for (const SamplePose& p : poses) {
    SamplePose q;
    q.pose.local = target.default_local;
    for (int j = 0; j < target.joint_count(); ++j) {
      const int s = source_joint[j];
      q.pose.local[j].rotation = p.pose.local[s].rotation;
      if (target.parents[j] < 0)
        q.pose.local[j].translation +=
            scale * (p.pose.local[s].translation - source.default_local[s].translation);
    }
    out.push_back(std::move(q));
  }
  return out;
}

void number_poses(std::vector<SamplePose>& poses) {
  for (size_t k = 0; k < poses.size(); ++k) {
    poses[k].clip = -1;
    poses[k].time = static_cast<double>(k);
  }
}

}  // namespace

Result<SamplePoseSourceReport> apply_sample_pose_source(Rig& rig, const std::string& source) {
  const std::string name = file_name_of(rig);
  SamplePoseSourceReport report;
  const bool humanoid = rig.humanoid.is_humanoid();
  if (source.empty() || source == "library") {
    if (source.empty() && !rig.samples.empty()) {
      report.poses = static_cast<int>(rig.samples.size());
      return report;
    }
    if (!humanoid) {
      if (source == "library")
        return Error{"--poses library: " + name +
                     " is not a humanoid (the built-in poses are for humanoids); give "
                     "it sample poses with --poses FILE (a glTF file with clips) or pose it by hand in the "
                     "window's Pose tab"};
      return Error{name +
                   " has no clips and is not a humanoid: give it sample poses with --poses FILE (a glTF "
                   "file with clips for the same skeleton) or pose it by hand in the window's Pose tab"};
    }
    rig.samples = library_sample_poses(rig.skeleton, rig.humanoid);
    number_poses(rig.samples);
    report.poses = static_cast<int>(rig.samples.size());
    report.line = (source.empty() ? name + " has no clips: " : name + ": ") + std::to_string(report.poses) +
                  " sample poses from the built-in humanoid library" +
                  (source.empty() ? " (--poses FILE for another file's clips)" : "");
    return report;
  }

  ImportOptions options;
  options.load_mesh = false;
  Result<Rig> other = import_gltf(source, options);
  if (!other) return Error{"--poses " + source + ": " + other.error()};
  const std::string other_name = std::filesystem::path(source).filename().string();
  if (other->samples.empty())
    return Error{"--poses " + source + ": " + other_name + " has no clips to take sample poses from"};
  int matched = 0;
  const std::vector<int> by_name = joints_by_name(other->skeleton, rig.skeleton, &matched);
  std::string how;
  if (!by_name.empty()) {
    rig.samples = poses_by_name(other->skeleton, other->samples, rig.skeleton, by_name);
    how = "mapped by joint name";
  } else if (humanoid && other->humanoid.is_humanoid()) {
    rig.samples =
        retarget_humanoid_poses(other->skeleton, other->humanoid, other->samples, rig.skeleton, rig.humanoid);
    how = "retargeted through the humanoid maps";
  } else {
    return Error{"--poses " + source + ": " + other_name + "'s skeleton does not match " + name + "'s (" +
                 std::to_string(matched) + " of " + std::to_string(rig.skeleton.joint_count()) +
                 " joint names in common, bind frames compared) and " +
                 (humanoid ? other_name + " is not a humanoid" : name + " is not a humanoid") +
                 ", so its poses cannot be mapped"};
  }
  number_poses(rig.samples);
  report.poses = static_cast<int>(rig.samples.size());
  report.line = name + ": " + std::to_string(report.poses) + " sample poses from the clips of " + other_name +
                " (" + how + ")";
  return report;
}

}  // namespace tangible::io
