// live_host: the host side of live mode shared by the GUI panel, `tangible record` and the headless
// pipeline: hw::DeviceState -> core's DeviceFrame (the input of core/live/live_session.h, the one session
// step both drive), and a complete simulated recording session (simulator over the real protocol ->
// decoder -> topology -> LiveSession (binding, genuine samples, live pose, recorder, journal) -> animated
// glTF export).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/calibration.h"
#include "core/device/device_binding.h"
#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/live/live_session.h"
#include "core/rig/rig.h"
#include "hw/device_state.h"

namespace tangible::app {

// Attached parts of a device state as binding input.
std::vector<PhysicalPart> physical_parts(const hw::DeviceState& state);
// The session step's input: attached parts and the newest DATA of every part that sent one.
DeviceFrame device_frame(const hw::DeviceState& state);
// The speed a real device's serial port opens at: the link of the plan's kit (Kit::link_baud, 250000 for the
// DIY kit), the paper's 230400 without a plan.
int serial_link_baud(const Plan* plan);
// Session options with the firmware's timing (hw/host_link.h) and pose interpolator `method`.
LiveSessionOptions live_session_options(const std::string& method = "");

struct SimulatedRecording {
  std::string rig_path, plan_path, out_path;  // out: .glb, .gltf, .vrm (the character's VRM kept) or .vrma
  std::string poses;                          // --poses SOURCE (app/rig_with_poses.h)
  bool announce_poses = true;                 // print where the poses come from (false: the caller did)
  std::string motion = "samples";             // samples | random | file
  std::string motion_file;
  std::string faults;               // hw/fault_spec.h, "" = none
  double seconds = 0;               // take length; 0 = one loop of the motion
  double seconds_per_sample = 2.0;  // --motion samples: each sample pose is reached every this
  std::string method;               // pose interpolator ("" = default)
  std::string take_name = "live take";
  std::string journal;    // "" = out_path + ".journal"
  bool realtime = false;  // pace the simulated clock to the wall clock
  bool keep_journal = false;
  double reduction_tolerance_degrees = kDefaultKeyToleranceDegrees;  // on export; 0 = every key
  // Blend shapes: free joints plugged beside the plan (F1, F2, ... at leaf joints), cycling through the
  // default mapping's four expressions (hw/motion.h); F1 drives the character's blend shapes through the
  // default mapping (core/device/morph_mapping.h), or, with `propose_mapping`, through the mapping fitted to
  // the clips that animate them. The take then holds the weights. 0: none. Errors: a character without
  // blend shapes.
  // With no plan_path, a character with only blend shapes (ImportReport::morph_only) runs on an empty plan:
  // F1 plugs into the host.
  int free_joints = 0;
  bool propose_mapping = false;
  // After every journal append, with the take time of the latest key now on disk (seconds).
  std::function<void(double take_seconds)> on_journal_flush;
};

struct RecordingResult {
  std::string out_path, samples_path, journal_path;  // samples: "" unless --motion samples
  int keys = 0;
  double duration = 0;      // seconds
  double bind_seconds = 0;  // simulated seconds until the device was bound
  int keys_written = 0;
  int keys_recorded = 0;  // channel keys before the reduction (what --reduce 0 writes)
  double reduction_error_degrees = 0;
  std::vector<TakeGap> gaps;  // of the recorded take
  LinkQuality link;           // messages of the bound joint parts received / lost
  // Per bound joint part (plan order, labels in part_labels): the DATA messages the decoder accepted during
  // the take and the keys of the bone it drives (each key of a part is a distinct message of it, so
  // part_keys[i] <= data_messages[i]).
  std::vector<std::string> part_labels;
  std::vector<uint64_t> data_messages;
  std::vector<uint64_t> part_keys;
  std::vector<uint64_t> samples_sent;  // per part: samples it sent during the take (decoder: arrived,
                                       // recovered from the next message, lost)
  std::vector<uint64_t> samples_recovered;  // per part: of them, recovered from the next message
  int weights_keys = 0;       // keys of the take that hold the blend-shape weights (free joints)
  uint64_t free_data_messages = 0;  // DATA messages of free joint F1 the decoder accepted during the take
  std::string mapping_note;   // how the free joint maps to the blend shapes, one line
  std::vector<std::string> notes;
  std::vector<std::string> repairs;  // of the character's own content in the export (io AnimationExportReport)
  std::string decompressed;          // "" unless the source was compressed (written uncompressed)
};

Result<RecordingResult> record_simulated_session(const SimulatedRecording& request);

// Recovers the takes of a journal left by a crash and exports them onto the rig's file.
Result<RecordingResult> recover_journal(const std::string& rig_path, const std::string& journal,
                                        const std::string& out_path);

}  // namespace tangible::app
