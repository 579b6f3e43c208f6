// Live panel: connect (serial ports, or the built-in simulator), part status from the topology with the
// link quality, automatic binding against the plan (differences in words), Calibrate, the virtual device
// (four angle sliders per joint part), root placement, recording (key / continuous takes, journaled), the
// take list (rename, delete, delete key, scrub with the take's gaps, play) and Export as glTF. The device,
// binding and live pose run in core's LiveSession (core/live/live_session.h), the same step `tangible record`
// drives; the takes, their journal and the export are the document's (app/model/document.h, take_ledger.h,
// session_export.h). This state holds what the panel shows and the connection, and is rebuilt for every
// character. The window (gui_app.cpp) owns one in its UiState, draws it in the Live tab (panels.h) and calls
// update_live every frame after Workspace::update.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/workspace.h"
#include "core/device/joint_angles.h"
#include "core/live/live_session.h"
#include "core/live/recorder.h"
#include "app/model/document.h"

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
  Document* doc = nullptr;                // the document of built_rig (its takes: recorder and journal)
  Recorder* recorder() const { return doc ? &doc->takes.recorder() : nullptr; }
  std::unique_ptr<LiveSession> session;  // device -> pose -> the document's recorder -> journal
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
  int rename_for = -1;         // the take whose name rename_buffer was filled with
  char export_path[512] = {};  // the field's text: the document's export_path
  std::string message;         // last action's outcome (also put on the status line when it changes)
  // What the panel last showed, to bring what changed into view (the takes and the message are at its foot).
  std::string shown_message;
  std::string shown_layout;   // source, binding, selected take, take count
  int follow_frames = 0;      // frames left to keep the panel scrolled to its foot
  float shown_height = 0.0f;  // the panel's contents' height last frame (points)
  // Calibrate far from straight: the readings and the question while the confirmation is open.
  std::vector<SensorReading> calibrate_readings;
  std::string calibrate_question;
};

void draw_live_panel(LivePanelState& state, Workspace& ws);
// Per frame: steps the live session from the device (or the sliders), poses the character (live, or the
// selected take during playback/scrub) and pauses the workspace's clip player while the device drives.
void update_live(LivePanelState& state, Workspace& ws, double dt_seconds);

// Why Record take cannot start now ("" when it can).
std::string record_blocked_reason(const LivePanelState& state, const Workspace& ws);

}  // namespace tangible::app
