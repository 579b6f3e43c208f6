// Live panel: connect (serial ports, or the built-in simulator), part status from the topology with the
// link quality, automatic binding against the plan (differences in words), Calibrate, the virtual device
// (four angle sliders per joint part), root placement, recording (key / continuous takes, journaled), the
// take list (rename, delete, delete key, scrub with the take's gaps, play) and Export as glTF. The device,
// binding, live pose, recorder and journal run in core's LiveSession (core/live/live_session.h), the same
// step `tangible record` drives; this state holds what the panel shows and the connection.
// Hook-up in the window (after Workspace::update):
//   static LivePanelState live;                       // one per window
//   if (ImGui::BeginTabItem("Live")) { draw_live_panel(live, ws); ImGui::EndTabItem(); }
//   update_live(live, ws, dt);                        // every frame, after ws.update(dt): poses the scene
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/workspace.h"
#include "core/device/joint_angles.h"
#include "core/live/live_session.h"
#include "core/live/recorder.h"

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

  // Connection.
  LiveSource source = LiveSource::kNone;
  std::vector<std::string> ports;  // last listing
  int port_index = 0;
  std::string connect_error;
  std::unique_ptr<hw::SerialReader> reader;
  std::shared_ptr<hw::DeviceSimulator> simulator;
  std::shared_ptr<const hw::DeviceState> state;  // newest published device state
  uint64_t stepped_version = 0;                  // the device state the session last stepped

  // What the session was built for (rebuilt when the rig or plan changes; a new rig resets the tab).
  std::shared_ptr<const Rig> built_rig;
  const Plan* built_plan = nullptr;
  std::vector<int> built_plan_signature;
  // A character with only blend shapes has no plan to reduce: its live session runs on this one, with no
  // parts, so that every joint part plugged in is a free joint for the blend-shape mapping.
  Plan blend_shapes_plan;
  std::unique_ptr<Recorder> recorder;    // the character's takes (also edited by the puppet panel)
  std::unique_ptr<LiveSession> session;  // device -> pose -> recorder -> journal
  std::unique_ptr<io::TakeJournalWriter> journal;
  std::string journal_path;
  std::string live_error;

  // UI.
  std::vector<JointAngles> virtual_angles;  // #parts, the virtual device's sliders (radians)
  int selected_part = -1;                   // -1: the first joint part
  float root_position[3] = {0, 0, 0};
  float root_yaw_degrees = 0.0f;
  bool drive_character = true;
  bool live_drives = false;      // the device (or sliders) posed the character this frame
  double clock = 0.0;            // seconds since the panel started (virtual device, playback)
  double keyframe_cursor = 0.0;  // seconds: where the next key goes in a keyframe take
  double keyframe_step = 0.5;
  int selected_take = -1;  // take id
  double take_start = 0.0;  // device (or virtual) clock at Record take: the take's time 0
  bool playing = false;
  double play_time = 0.0;
  char rename_buffer[128] = {};
  char export_path[512] = {};
  float reduce_tolerance = static_cast<float>(kDefaultKeyToleranceDegrees);  // degrees, 0 = every key
  std::string message;                                                       // last action's outcome
  bool recovery_checked = false;
  std::map<int, size_t> exported;  // take id -> its key count at the last successful export
};

void draw_live_panel(LivePanelState& state, Workspace& ws);
// Per frame: steps the live session from the device (or the sliders), poses the character (live, or the
// selected take during playback/scrub) and pauses the workspace's clip player while the device drives.
void update_live(LivePanelState& state, Workspace& ws, double dt_seconds);

// Why Record take cannot start now ("" when it can).
std::string record_blocked_reason(const LivePanelState& state, const Workspace& ws);
// Takes recorded or changed since the last successful export (0 = nothing to lose).
int unexported_take_count(const LivePanelState& state);
// The unsaved-work question's Discard: forgets every take and deletes the character's journal, so that
// opening the character again recovers nothing (a crash, with no answer, leaves the journal to recover).
void discard_takes(LivePanelState& state);
// Exports every take to state.export_path (as the Export button does); false + `message` on failure.
bool export_all_takes(LivePanelState& state, Workspace& ws, std::string* message);

}  // namespace tangible::app
