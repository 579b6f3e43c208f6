// Live panel: connect (serial ports, or the built-in simulator), part status from the topology, automatic
// binding against the plan (differences in words), Calibrate, the virtual device (four angle sliders per
// joint part), root placement, recording (key / continuous takes, journaled), the take list (rename,
// delete, delete key, scrub, play) and Export as glTF. Hook-up in the window (after Workspace::update):
//   static LivePanelState live;                       // one per window
//   if (ImGui::BeginTabItem("Live")) { draw_live_panel(live, ws); ImGui::EndTabItem(); }
//   update_live(live, ws, dt);                        // every frame, after ws.update(dt): poses the scene
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/workspace.h"
#include "core/device/calibration.h"
#include "core/device/device_binding.h"
#include "core/device/joint_angles.h"
#include "core/live/live_pose.h"
#include "core/live/recorder.h"
#include "core/rig/transform.h"

namespace tangible::hw {
class SerialReader;
class DeviceSimulator;
struct DeviceState;
}  // namespace tangible::hw
namespace tangible::io {
class TakeJournalWriter;
}

namespace tangible::app {

enum class LiveSource { kNone, kVirtual, kSimulator, kSerial };

struct LivePanelState {
  LivePanelState();
  ~LivePanelState();

  LiveSource source = LiveSource::kNone;
  std::vector<std::string> ports;  // last listing
  int port_index = 0;
  std::string connect_error;
  std::unique_ptr<hw::SerialReader> reader;
  std::shared_ptr<hw::DeviceSimulator> simulator;
  std::shared_ptr<const hw::DeviceState> state;  // newest published device state

  // What the live pose was built for (rebuilt when the rig or plan changes).
  const Rig* built_rig = nullptr;
  const Plan* built_plan = nullptr;
  size_t built_plan_parts = 0;
  std::optional<LivePose> live;
  std::string live_error;

  DeviceBinding binding;
  std::vector<JointAngles> angles;          // #parts, calibrated (device) or from the sliders (virtual)
  std::vector<JointAngles> virtual_angles;  // #parts, the virtual device's sliders (radians)
  int selected_part = 0;
  Trs root_placement;
  float root_yaw_degrees = 0.0f;
  bool drive_character = true;

  // Recording.
  std::unique_ptr<Recorder> recorder;
  std::unique_ptr<io::TakeJournalWriter> journal;
  std::string journal_path;
  double last_journal_flush = 0.0;  // seconds (panel clock)
  double clock = 0.0;               // seconds since the panel started
  double take_start = 0.0;
  double keyframe_cursor = 0.0;  // seconds: where the next key goes in a keyframe take
  double keyframe_step = 0.5;
  int selected_take = -1;  // take id
  int selected_key = -1;
  bool playing = false;
  double play_time = 0.0;
  char rename_buffer[128] = {};
  char export_path[512] = {};
  float reduce_tolerance = 0.0f;  // degrees, 0 = every key
  std::string message;            // last action's outcome
  bool recovery_checked = false;
};

void draw_live_panel(LivePanelState& state, Workspace& ws);
// Per frame: reads the device (or the sliders), updates the live pose, feeds the recorder and its journal,
// and poses the character (live, or the selected take during playback/scrub).
void update_live(LivePanelState& state, Workspace& ws, double dt_seconds);

}  // namespace tangible::app
