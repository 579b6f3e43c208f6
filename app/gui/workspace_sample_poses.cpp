// The workspace's sample poses: where they come from (Inspect's "Sample poses from": the file's clips, the
// built-in humanoid library or another file, an undoable choice) and the poses made by hand in the Pose tab
// ("Add as sample pose"), kept after the chosen source's; which of them the reduction takes.
#include <algorithm>

#include "app/gui/workspace.h"

namespace tangible::app {

bool Workspace::apply_sample_poses(const SamplePoseChoice& choice) {
  if (!rig_) return false;
  auto line = apply_sample_pose_choice(*rig_, own_samples_, choice);
  if (!line) {
    sample_poses_error = line.error();
    return false;
  }
  // The hand-made poses (Pose tab) stay, after the chosen source's.
  samples_before_hand_ = rig_->samples.size();
  sync_hand_poses();
  sample_poses = choice;
  sample_poses_line = line.value();
  sample_poses_error.clear();
  sample_cursor = 0;
  return true;
}

bool Workspace::choose_sample_poses(const SamplePoseChoice& choice) {
  if (!rig_ || !doc_) return false;
  if (job.running()) {
    sample_poses_error = "a reduction is running: cancel it before changing the sample poses";
    return false;
  }
  if (choice == sample_poses) return true;
  const SamplePoseChoice before = sample_poses;
  if (!apply_sample_poses(choice)) {
    status_line = "sample poses not changed: " + sample_poses_error;
    return false;
  }
  status_line = "sample poses: " + sample_poses_line;
  // Undo and redo apply the choices again (another file is read again): false when it no longer applies.
  doc_->undo.push({EditKind::kSamplePoses,
                   [this, before] { return !job.running() && apply_sample_poses(before); },
                   [this, choice] { return !job.running() && apply_sample_poses(choice); }});
  return true;
}

bool Workspace::add_hand_pose(const Pose& pose) {
  if (!rig_ || pose.local.size() != static_cast<size_t>(rig_->skeleton.joint_count())) return false;
  Pose p;
  p.local = pose.local;  // the blend shapes are not part of a sample pose
  hand_poses_.push_back(std::move(p));
  sync_hand_poses();
  hand_poses_unsaved = true;
  return true;
}

bool Workspace::remove_last_hand_pose() {
  if (!rig_ || hand_poses_.empty()) return false;
  hand_poses_.pop_back();
  sync_hand_poses();
  hand_poses_unsaved = true;
  return true;
}

void Workspace::sync_hand_poses() {
  if (!rig_) return;
  rig_->samples.resize(std::min(samples_before_hand_, rig_->samples.size()));
  int numbered = 0;  // clip -1 poses already there (the humanoid library's are numbered 0, 1, ...)
  for (const SamplePose& sp : rig_->samples) numbered += sp.clip < 0;
  for (const Pose& p : hand_poses_) {
    SamplePose sp;
    sp.clip = -1;
    sp.time = static_cast<double>(numbered++);
    sp.pose = p;
    rig_->samples.push_back(std::move(sp));
  }
}

std::vector<int> Workspace::used_samples() const {
  std::vector<int> out;
  if (!rig_) return out;
  for (size_t i = 0; i < rig_->samples.size(); ++i) {
    const int c = rig_->samples[i].clip;
    if (c < 0 || c >= static_cast<int>(clip_used.size()) || clip_used[c]) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace tangible::app
