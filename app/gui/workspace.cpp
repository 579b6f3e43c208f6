#include "app/gui/workspace.h"

#include <algorithm>
#include <filesystem>

#include "app/assets_dir.h"
#include "app/model/plan_load.h"
#include "app/output_location.h"
#include "core/rig/clip_sampling.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/morphing.h"
#include "io/calibration_json.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"
#include "io/plan_json.h"
#include "io/project_json.h"
#include "render/skeleton_overlay.h"

namespace fs = std::filesystem;

namespace tangible::app {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && std::equal(tail.rbegin(), tail.rend(), s.rbegin(), [](char a, char b) {
           return std::tolower(a) == std::tolower(b);
         });
}

// "folder/Dragon.tangible.json" -> "folder/Dragon.plan.json".
std::string plan_path_for(const std::string& project_path) {
  fs::path p(project_path);
  std::string stem = p.filename().string();
  if (const auto dot = stem.find(".tangible.json"); dot != std::string::npos)
    stem.resize(dot);
  else
    stem = p.stem().string();
  return (p.parent_path() / (stem + ".plan.json")).string();
}

// How a project file refers to `target`: relative when it sits in the project's folder (the pair can be
// moved together), else absolute.
std::string stored_path(const std::string& project_path, const std::string& target) {
  const fs::path folder = fs::absolute(project_path).parent_path().lexically_normal();
  const fs::path t = fs::absolute(target).lexically_normal();
  return t.parent_path() == folder ? t.filename().string() : t.string();
}

}  // namespace

Workspace::Workspace() {
  std::error_code ec;
  const fs::path kits = fs::path(assets_dir()) / "kits";
  std::vector<fs::path> files;
  for (fs::directory_iterator it(kits, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json") files.push_back(it->path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    auto kit = io::read_kit(f.string());
    if (kit)
      shipped_kits.push_back({f.filename().string(), f.string(), std::move(kit.value())});
    else
      status_line = kit.error();
  }
  // The shipped default kit first, if there is one.
  for (size_t i = 0; i < shipped_kits.size(); ++i)
    if (shipped_kits[i].name == "default.json")
      std::rotate(shipped_kits.begin(), shipped_kits.begin() + i, shipped_kits.begin() + i + 1);
  if (!shipped_kits.empty()) {
    choose_kit(0);
  } else {
    kit = Kit{};
    kit.name = "manual";
    kit.joints = 6;
  }
}

Workspace::~Workspace() = default;

void Workspace::choose_kit(int index) {
  if (index < 0 || index >= static_cast<int>(shipped_kits.size())) return;
  kit_index = index;
  kit = shipped_kits[index].kit;
}

bool Workspace::open(const std::string& path) {
  const bool ok = ends_with(path, ".tangible.json") || ends_with(path, ".json")
                      ? open_project(path)
                      : open_character(path, nullptr);
  if (!ok) status_line = "could not open " + fs::path(path).filename().string() + " (see the red box)";
  return ok;
}

void Workspace::clear_plan_state() {
  plan.reset();
  curve.clear();
  reduction_error.clear();
  reduction_seconds = 0.0;
  plan_unsaved = false;
  save_feedback.clear();
  opened_project_.clear();
}

void Workspace::close() {
  if (job.running()) {
    load_error = "a reduction is running: cancel it before closing the character";
    return;
  }
  if (scene_) scene_->remove_from(renderer);
  scene_.reset();
  doc_.reset();
  rig_.reset();
  clear_plan_state();
  load_error.clear();
  clip_used.clear();
  blend_shapes.reset(nullptr);
  source = PoseSource::kBind;
  playback = {};
  status_line = "closed: open a character to start";
}

bool Workspace::open_character(const std::string& path, const std::vector<std::string>* sample_clips,
                               const std::string& opened_from) {
  if (job.running()) {
    load_error = "a reduction is running: cancel it before opening another character";
    return false;
  }
  auto loaded = io::import_gltf(path);
  if (!loaded) {
    load_error = loaded.error();
    return false;
  }
  std::vector<SamplePose> own_samples = loaded->samples;
  auto rig = std::make_shared<Rig>(std::move(loaded.value()));
  auto scene = render::CharacterScene::create(*rig);
  if (!scene) {
    load_error = scene.error();
    return false;
  }
  if (scene_) scene_->remove_from(renderer);
  rig_ = std::move(rig);
  scene_ = std::move(scene.value());
  scene_->add_to(renderer);
  load_error.clear();
  clear_plan_state();
  blend_shapes.reset(rig_.get());
  hand_poses_.clear();
  hand_poses_unsaved = false;
  // A character without clips that is a humanoid (a VRM avatar, say) takes the built-in humanoid pose library
  // as its sample poses, as the commands do (io/sample_pose_source.h), so that Reduce has poses to span; any
  // other file keeps its own clips' (none, for a non-humanoid without clips: the line says what to do).
  own_samples_ = std::move(own_samples);
  sample_poses = default_sample_pose_choice(*rig_);
  apply_sample_poses(sample_poses);
  clip_used.assign(rig_->clips.size(), 1);
  if (sample_clips && !sample_clips->empty())
    for (size_t c = 0; c < rig_->clips.size(); ++c)
      clip_used[c] =
          std::find(sample_clips->begin(), sample_clips->end(), rig_->clips[c].name) != sample_clips->end();
  playback = {};
  playback.clip = rig_->clips.empty() ? -1 : 0;
  playback.playing = !rig_->clips.empty();
  source = rig_->clips.empty() ? PoseSource::kBind : PoseSource::kClip;
  sample_cursor = device_sample_cursor = 0;
  frame_camera();
  recent.add(path);
  status_line = "opened " + fs::path(path).filename().string();
  if (rig_->clips.empty())
    status_line += sample_poses.kind == SamplePoseKind::kLibrary ? "; no clips: " + sample_poses_line
                                                                 : "; " + sample_poses_line;
  // The character's document: its takes (with what a crashed session left in its journal), keys, undo
  // history and export path, in the folder of the file opened.
  doc_ = document_for(rig_, opened_from.empty() ? path : opened_from);
  if (!doc_->message.empty()) status_line += "; " + doc_->message;
  update(0.0);
  return true;
}

bool Workspace::open_project(const std::string& path) {
  auto project = io::read_project(path);
  if (!project) {
    load_error = project.error();
    return false;
  }
  const std::string character = io::resolve_project_path(path, project->character);
  if (!open_character(character, &project->sample_clips, path)) {
    load_error = path + ": " + load_error;
    return false;
  }
  recent.add(path);
  opened_project_ = path;
  if (!project->sample_pose_kind.empty()) {
    SamplePoseChoice choice;
    choice.kind = sample_pose_kind_from_name(project->sample_pose_kind).value_or(SamplePoseKind::kClips);
    if (choice.kind == SamplePoseKind::kFile)
      choice.path = io::resolve_project_path(path, project->sample_pose_path);
    if (!apply_sample_poses(choice)) load_error = path + ": sample_pose_source: " + sample_poses_error;
  }
  // Hand-made sample poses before the plan: a plan made from them names them among its samples.
  for (size_t i = 0; i < project->hand_poses.size(); ++i) {
    const io::Project::HandPose& h = project->hand_poses[i];
    const size_t J = static_cast<size_t>(rig_->skeleton.joint_count());
    if (h.rotations.size() != J) {
      load_error = path + ": hand_poses[" + std::to_string(i) + "]: " + std::to_string(h.rotations.size()) +
                   " rotations for a character of " + std::to_string(J) + " joints (not used)";
      continue;
    }
    Pose p;
    p.local = rig_->skeleton.bind_local;
    for (size_t j = 0; j < J; ++j) {
      p.local[j].rotation = h.rotations[j];
      p.local[j].translation = h.translations[j];
    }
    hand_poses_.push_back(std::move(p));
  }
  sync_hand_poses();
  if (project->kit) {
    kit = *project->kit;
    kit_index = -1;
    for (size_t i = 0; i < shipped_kits.size(); ++i)
      if (shipped_kits[i].name == project->kit_source) kit_index = static_cast<int>(i);
  }
  std::vector<std::string> warnings;
  if (!project->plan.empty()) {
    auto loaded = load_plan_for(*rig_, io::resolve_project_path(path, project->plan));
    if (!loaded) {
      load_error = loaded.error();
    } else {
      plan = std::move(loaded->plan);
      warnings = loaded->report.warnings;
      apply_plan_marks();
      curve = project->curve;
      reduction_seconds =
          project->reduction_seconds > 0 ? project->reduction_seconds : plan->timings.total_seconds;
    }
  }
  if (!project->morph_mapping.sources.empty() || !project->morph_mapping.rows.empty()) {
    const Plan* shown_plan = plan ? &*plan : nullptr;
    if (Status s = blend_shapes.restore(*rig_, shown_plan, project->morph_mapping, path); !s)
      load_error = s.error();
  }
  if (project->calibration_json != "null") {
    auto c = io::parse_calibration(project->calibration_json, path + ": calibration");
    if (c)
      calibration = std::move(c.value());
    else
      load_error = c.error();
  }
  Report opened{"opened project " + fs::path(path).filename().string(), warnings};
  if (!load_error.empty()) opened.message += ", with a problem (see the red box)";
  if (doc_ && !doc_->message.empty()) opened.message += "; " + doc_->message;
  status_line = opened.line();
  return true;
}

void Workspace::frame_camera() {
  if (scene_) scene_->frame_camera(camera, view_aspect);
}

bool Workspace::start_reduction() {
  if (!rig_) {
    reduction_error = "open a character first";
    return false;
  }
  if (job.running()) return false;
  if (morph_only(*rig_)) {
    reduction_error = "this character has only blend shapes: map joints or sliders to them in Blend shapes";
    return false;
  }
  // The reduction sees only the chosen clips' sample poses.
  auto subset = std::make_shared<Rig>(*rig_);
  subset->samples.clear();
  for (int i : used_samples()) subset->samples.push_back(rig_->samples[i]);
  if (subset->samples.empty()) {
    reduction_error = rig_->clips.empty() || rig_->samples.empty()
                          ? "no sample poses: choose where they come from in Inspect (Sample poses from), or "
                            "pose the character in the Pose tab and press \"Add as sample pose\" (a few "
                            "different poses), then Reduce"
                          : "no sample poses: tick at least one clip in Inspect (or add poses by hand in the "
                            "Pose tab)";
    return false;
  }
  reduction_error.clear();
  return job.start(subset, kit, compute_curve ? kit.joints : 0, max_samples);
}

void Workspace::poll_reduction() {
  if (!job.finished()) return;
  ReductionOutcome outcome = job.take();
  reduction_seconds = outcome.seconds;
  if (!outcome.plan) {
    reduction_error = outcome.error;
    return;
  }
  plan = std::move(outcome.plan);
  curve = std::move(outcome.curve);
  reduction_error.clear();
  plan_unsaved = true;
  save_feedback.clear();
  apply_plan_marks();
  blend_shapes.plan_changed(&*plan);  // plan joints of the mapping must still be joint parts
  status_line = "reduced in " + std::to_string(static_cast<int>(outcome.seconds + 0.5)) + " s";
}

void Workspace::apply_plan_marks() {
  if (!scene_) return;
  if (plan)
    scene_->set_marks(render::bone_marks_from_plan(*plan, rig_->skeleton.joint_count()));
  else
    scene_->clear_marks();
}

void Workspace::update(double dt) {
  const bool puppet = puppet_drives_pose;
  puppet_drives_pose = false;
  if (!rig_ || !scene_ || live_drives_pose || puppet) return;
  const Skeleton& skeleton = rig_->skeleton;
  Pose pose;
  switch (source) {
    case PoseSource::kBind:
      pose = bind_pose(skeleton);
      break;
    case PoseSource::kClip: {
      if (playback.clip < 0 || playback.clip >= static_cast<int>(rig_->clips.size())) {
        pose = bind_pose(skeleton);
        break;
      }
      const Clip& clip = rig_->clips[playback.clip];
      if (playback.playing) {
        playback.time += dt * playback.speed;
        if (clip.duration > 0 && playback.time > clip.duration) {
          if (playback.loop)
            playback.time = std::fmod(playback.time, clip.duration);
          else
            playback.time = clip.duration, playback.playing = false;
        }
      }
      pose = sample_clip(skeleton, clip, playback.time);
      sample_clip_weights(rig_->mesh.morphs, clip, playback.time, pose.weights);
      break;
    }
    case PoseSource::kSample: {
      const auto used = used_samples();
      if (used.empty()) {
        pose = bind_pose(skeleton);
        break;
      }
      sample_cursor = std::clamp(sample_cursor, 0, static_cast<int>(used.size()) - 1);
      const SamplePose& sample = rig_->samples[used[sample_cursor]];
      pose = sample.pose;
      if (static_cast<int>(pose.weights.size()) != rig_->mesh.morph_channel_count() && sample.clip >= 0 &&
          sample.clip < static_cast<int>(rig_->clips.size()))
        sample_clip_weights(rig_->mesh.morphs, rig_->clips[sample.clip], sample.time, pose.weights);
      break;
    }
    case PoseSource::kDeviceSample: {
      if (!plan || plan->samples.empty()) {
        pose = bind_pose(skeleton);
        break;
      }
      device_sample_cursor = std::clamp(device_sample_cursor, 0, static_cast<int>(plan->samples.size()) - 1);
      const PlanSample& s = plan->samples[device_sample_cursor];
      if (s.clip >= 0 && s.clip < static_cast<int>(rig_->clips.size())) {
        pose = sample_clip(skeleton, rig_->clips[s.clip], s.time);
        sample_clip_weights(rig_->mesh.morphs, rig_->clips[s.clip], s.time, pose.weights);
      } else {
        pose = default_pose(skeleton);
      }
      // The device-reached local rotations replace the clip's (translations stay the sample's).
      if (static_cast<int>(s.local_rotations.size()) == skeleton.joint_count())
        for (int j = 0; j < skeleton.joint_count(); ++j) pose.local[j].rotation = s.local_rotations[j];
      break;
    }
  }
  if (pose.local.size() == static_cast<size_t>(skeleton.joint_count())) show_pose(std::move(pose));
}

void Workspace::show_pose(Pose pose) {
  if (!rig_ || !scene_) return;
  blend_shapes.apply(*rig_, plan ? &*plan : nullptr, pose);
  report_pose_problem(scene_->set_pose(pose));
}

void Workspace::show_skinned_pose(Pose pose, const Matrix4dVector& world, const Matrix4dVector& skin) {
  if (!rig_ || !scene_) return;
  blend_shapes.apply(*rig_, plan ? &*plan : nullptr, pose);
  report_pose_problem(scene_->set_skinned_pose(world, skin, pose.weights));
}

void Workspace::report_pose_problem(const Status& shown) {
  if (shown) return;
  const std::string line = "cannot show the pose: " + shown.error();
  if (status_line != line) status_line = line;  // once, not every frame
}

std::string Workspace::output_folder() const {
  if (!rig_) return user_output_root();
  return output_folder_for(opened_project_.empty() ? rig_->source_path : opened_project_);
}

std::string Workspace::project_path() const {
  if (!rig_) return std::string();
  if (!opened_project_.empty() && output_folder() == fs::path(opened_project_).parent_path().string())
    return opened_project_;
  const std::string beside = io::project_path_for(rig_->source_path);
  return (fs::path(output_folder()) / fs::path(beside).filename()).string();
}

bool Workspace::save_project() {
  if (!rig_) return false;
  const std::string path = project_path();
  const auto fail = [&](const std::string& why) {
    save_feedback = "Not saved: " + why;
    save_feedback_ok = false;
    status_line = save_feedback;
    return false;
  };
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  if (ec) return fail(fs::path(path).parent_path().string() + ": cannot create the folder: " + ec.message());
  io::Project project;
  project.character = stored_path(path, rig_->source_path);
  project.kit = kit;
  project.kit_source = kit_index >= 0 ? shipped_kits[kit_index].name : "";
  for (size_t c = 0; c < rig_->clips.size(); ++c)
    if (clip_used[c]) project.sample_clips.push_back(rig_->clips[c].name);
  project.sample_pose_kind = sample_pose_kind_name(sample_poses.kind);
  if (sample_poses.kind == SamplePoseKind::kFile)
    project.sample_pose_path = stored_path(path, sample_poses.path);
  if (plan) {
    const std::string plan_file = plan_path_for(path);
    if (Status s = io::write_plan(*plan, *rig_, plan_file); !s) return fail(s.error());
    project.plan = fs::path(plan_file).filename().string();
    project.reduction_seconds = reduction_seconds;
    project.curve = curve;
  }
  project.morph_mapping = blend_shapes.mapping;
  for (int c = 0; c < rig_->mesh.morph_channel_count(); ++c)
    project.morph_channel_names.push_back(morph_channel_name(rig_->mesh, c));
  for (const Pose& p : hand_poses_) {
    io::Project::HandPose h;
    for (const Trs& t : p.local) {
      h.rotations.push_back(t.rotation);
      h.translations.push_back(t.translation);
    }
    project.hand_poses.push_back(std::move(h));
  }
  if (!calibration.parts.empty()) project.calibration_json = io::calibration_to_json_text(calibration);
  if (Status s = io::write_project(project, path); !s) return fail(s.error());
  recent.add(path);
  opened_project_ = path;
  plan_unsaved = false;
  blend_shapes.unsaved = false;
  hand_poses_unsaved = false;
  save_feedback = "Saved to " + path;
  save_feedback_ok = true;
  status_line = "saved " + path;
  return true;
}

}  // namespace tangible::app
