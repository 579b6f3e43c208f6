#include "app/model/sample_pose_choice.h"

#include <filesystem>

#include "io/sample_pose_source.h"

namespace tangible::app {

const char* sample_pose_kind_name(SamplePoseKind kind) {
  switch (kind) {
    case SamplePoseKind::kClips:
      return "clips";
    case SamplePoseKind::kLibrary:
      return "library";
    case SamplePoseKind::kFile:
      return "file";
  }
  return "clips";
}

std::optional<SamplePoseKind> sample_pose_kind_from_name(const std::string& name) {
  for (SamplePoseKind k : {SamplePoseKind::kClips, SamplePoseKind::kLibrary, SamplePoseKind::kFile})
    if (name == sample_pose_kind_name(k)) return k;
  return std::nullopt;
}

SamplePoseChoice default_sample_pose_choice(const Rig& rig) {
  SamplePoseChoice c;
  if (rig.clips.empty() && rig.humanoid.is_humanoid()) c.kind = SamplePoseKind::kLibrary;
  return c;
}

Result<std::string> apply_sample_pose_choice(Rig& rig, const std::vector<SamplePose>& own_samples,
                                             const SamplePoseChoice& choice) {
  if (choice.kind == SamplePoseKind::kClips) {
    rig.samples = own_samples;
    if (rig.clips.empty()) return std::string(kNoClipsHint);
    return std::to_string(rig.samples.size()) + " sample poses from this file's " +
           std::to_string(rig.clips.size()) + (rig.clips.size() == 1 ? " clip" : " clips");
  }
  if (choice.kind == SamplePoseKind::kFile && choice.path.empty())
    return Error{"another file's clips: no file chosen"};
  std::vector<SamplePose> before = rig.samples;
  auto applied =
      io::apply_sample_pose_source(rig, choice.kind == SamplePoseKind::kLibrary ? "library" : choice.path);
  if (!applied) {
    rig.samples = std::move(before);
    return Error{applied.error()};
  }
  if (choice.kind == SamplePoseKind::kLibrary)
    return std::to_string(applied->poses) + " sample poses from the built-in humanoid library";
  // "dancer.glb: 24 sample poses from the clips of X (mapped ...)" without the character's own name.
  const std::string& line = applied->line;
  const auto colon = line.find(": ");
  return colon == std::string::npos ? line : line.substr(colon + 2);
}

}  // namespace tangible::app
