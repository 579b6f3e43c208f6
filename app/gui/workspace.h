// Workspace: everything the window shows and edits, apart from how it is drawn: the loaded character and
// its scene, the chosen sample clips, the kit, the reduction job and its plan, the pose on screen and the
// project file. Panels (panels.h) read and change it; gui_app.cpp owns it and the window.
// Lives on the UI thread, with the GL context current (it owns GL resources through the scene).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/blend_shape_control.h"
#include "app/gui/recent_files.h"
#include "app/gui/reduction_job.h"
#include "app/model/document.h"
#include "app/model/sample_pose_choice.h"
#include "core/device/calibration.h"
#include "core/device/kit.h"
#include "core/device/plan.h"
#include "core/reduction/reduction.h"
#include "core/rig/rig.h"
#include "render/character_scene.h"
#include "render/orbit_camera.h"
#include "render/scene_renderer.h"

namespace tangible::app {

// What the character shows.
enum class PoseSource { kBind, kClip, kSample, kDeviceSample };

struct Playback {
  int clip = -1;        // index into Rig::clips
  double time = 0.0;    // seconds
  bool playing = false;
  float speed = 1.0f;
  bool loop = true;
};

struct ShippedKit {
  std::string name;  // file name, "default.json"
  std::string path;
  Kit kit;
};

class Workspace {
 public:
  Workspace();
  ~Workspace();

  // Opens a character (.glb/.gltf) or a project (.tangible.json). On failure the previous character stays,
  // `load_error` says why (shown in the window) and the status line says that the file was not opened.
  bool open(const std::string& path);
  // File > New: back to the start screen, no character (the kit and the calibration stay).
  void close();
  bool has_character() const { return rig_ != nullptr; }
  const Rig& rig() const { return *rig_; }
  std::shared_ptr<const Rig> rig_ptr() const { return rig_; }
  render::CharacterScene& scene() { return *scene_; }
  // The open character's document (app/model/document.h): its takes, keys, undo history, export path and
  // message. A new one on every open, none after close(): nothing of a character survives it.
  Document* doc() { return doc_.get(); }
  const Document* doc() const { return doc_.get(); }
  render::SceneRenderer renderer;
  render::OrbitCamera camera;
  void frame_camera();
  float view_aspect = 1.2f;  // width / height of the 3D view, kept up to date by the window

  std::string load_error;   // last open() failure, "" when fine
  std::string status_line;  // last action's outcome ("saved Dragon.tangible.json"), with its warnings
  bool last_export_ok = false;  // the last File > Export succeeded (app/gui/document_actions.h)
  RecentFiles recent;

  // Sample clips: which clips' keyframes count as sample poses (#clips, 1 = used).
  std::vector<uint8_t> clip_used;
  std::vector<int> used_samples() const;  // indices into Rig::samples whose clip is used

  // Where the sample poses come from (issue 26: Inspect's "Sample poses from", saved in the project): the
  // file's clips, the built-in humanoid library (the default for a humanoid without clips) or another
  // file's clips. `sample_poses_line` says how many come from where; `sample_poses_error` why the last
  // choice was refused ("" when it was not).
  SamplePoseChoice sample_poses;
  std::string sample_poses_line;
  std::string sample_poses_error;
  // Takes the poses of `choice`, as an edit of the document's undo history; false (the reason in
  // sample_poses_error) keeps the poses there were. Refused while a reduction runs.
  bool choose_sample_poses(const SamplePoseChoice& choice);
  // Sample poses posed by hand (Pose tab, "Add as sample pose"; issue 26): #J local transforms each, saved in
  // the project ("hand_poses"). They are also the last Rig::samples (clip -1, numbered after the other clip
  // -1 poses, such as the humanoid library's), so Inspect shows them and Reduce uses them beside the clips.
  const std::vector<Pose>& hand_poses() const { return hand_poses_; }
  // Adds one (a pose of this character: #J locals) / removes the last; false when none fits or is left.
  bool add_hand_pose(const Pose& pose);
  bool remove_last_hand_pose();
  bool hand_poses_unsaved = false;  // added or removed since the project was saved or opened

  // Kit.
  std::vector<ShippedKit> shipped_kits;  // assets/kits/*.json
  int kit_index = -1;                    // into shipped_kits; -1 once edited
  Kit kit;
  void choose_kit(int index);

  // Reduction.
  ReductionJob job;
  bool compute_curve = true;
  // Sample poses the reduction uses at most (farthest-point subset; 0 = all), as `tangible reduce
  // --max-samples`: more follow the animation more closely and take longer.
  int max_samples = ReductionOptions{}.max_samples;
  std::optional<Plan> plan;
  std::vector<CurvePoint> curve;
  std::string reduction_error;
  double reduction_seconds = 0.0;  // of the plan on screen (restored from its project), 0 = unknown
  bool plan_unsaved = false;       // a reduction finished since the last save or open
  bool start_reduction();  // false when running or nothing loaded (reason in reduction_error)
  void poll_reduction();   // takes a finished job's result (call once a frame)

  // Pose on screen.
  PoseSource source = PoseSource::kBind;
  Playback playback;
  int sample_cursor = 0;         // into used_samples()
  int device_sample_cursor = 0;  // into plan->samples
  void update(double dt_seconds);  // advances playback and poses the scene
  // Set by the Live tab while the device drives the character: update() neither advances the clip player
  // nor poses the scene (the live session's own pass does, once a frame).
  bool live_drives_pose = false;
  // Set by the Pose tab each frame the mouse puppet poses the character; update() clears it and, while it
  // was set, leaves the scene to the puppet (the clip player is paused and says so).
  bool puppet_drives_pose = false;

  // Blend shapes (issue 18): the morph weights of every pose shown (a clip's, the mapping's, the Blend
  // shapes panel's sliders); its mapping is saved in the project. Reset when a character opens.
  BlendShapeControl blend_shapes;
  // Shows `pose` on the character, with its weights completed by blend_shapes (every pose the window shows
  // goes through here: the clip player, the puppet, the live device, a take's playback).
  void show_pose(Pose pose);
  // The same for a pose whose skinning is done (the live device's pass): `pose` gives the locals the
  // mapping reads, world/skin the matrices.
  void show_skinned_pose(Pose pose, const Matrix4dVector& world, const Matrix4dVector& skin);

  // Live mode: the zero of every physical joint part (by part id). It belongs to the device, not the
  // character, so it stays when another character is opened; saved in and restored from the project.
  DeviceCalibration calibration;

  // Project: where it was opened from, else beside the character when that folder is the user's and
  // writable, else in the per-user folder (app/output_location.h). The plan file goes beside it.
  std::string project_path() const;
  bool save_project();
  std::string save_feedback;     // shown next to the Save button: "Saved to ..." or why not
  bool save_feedback_ok = false;
  // Folder for this character's other outputs (booklet, takes), same rule as the project.
  std::string output_folder() const;

 private:
  // `opened_from`: the project being opened, "" for a bare character.
  bool open_character(const std::string& path, const std::vector<std::string>* sample_clips,
                      const std::string& opened_from = "");
  bool open_project(const std::string& path);
  void apply_plan_marks();
  // Replaces the rig's sample poses by `choice`'s (no undo entry); false: sample_poses_error says why.
  bool apply_sample_poses(const SamplePoseChoice& choice);
  // A pose the scene refused (sizes that do not fit) goes to the status line.
  void report_pose_problem(const Status& shown);
  // Forgets the plan and everything made from it (curve, errors, save state, project path): what opening
  // another character or closing this one must not carry over.
  void clear_plan_state();
  void sync_hand_poses();  // rewrites the hand poses at the end of rig_->samples
  std::vector<Pose> hand_poses_;
  size_t samples_before_hand_ = 0;  // rig_->samples that are not hand poses (they come first)
  std::string opened_project_;  // project file the workspace came from, "" for a bare character
  std::shared_ptr<Rig> rig_;
  std::vector<SamplePose> own_samples_;  // the sample poses of the character's own clips, as imported
  std::unique_ptr<render::CharacterScene> scene_;
  std::unique_ptr<Document> doc_;
};

}  // namespace tangible::app
