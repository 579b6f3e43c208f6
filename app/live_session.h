// live_session: the host side of live mode shared by the GUI panel, `tangible record` and the headless
// pipeline: topology -> binding input, device state -> calibrated joint angles, and a complete simulated
// recording session (simulator over the real protocol -> decoder -> topology -> binding -> live pose ->
// recorder + journal -> animated glTF export).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/device/calibration.h"
#include "core/device/device_binding.h"
#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/common/result.h"
#include "core/rig/rig.h"
#include "hw/device_state.h"

namespace tangible::app {

// Seconds between two angle messages of a joint part: the parts send at 50 Hz (firmware TG_DATA_PERIOD_MS).
inline constexpr double kDeviceFramePeriod = 0.02;

// Attached parts of a device state as binding input.
std::vector<PhysicalPart> physical_parts(const hw::DeviceState& state);

// Calibrated model angles of every plan part (#parts; splitters and unheard joints stay zero). Returns the
// number of joint parts whose angles were known.
int device_angles(const hw::DeviceState& state, const DeviceBinding& binding, const Plan& plan,
                  const DeviceCalibration& calibration, std::vector<JointAngles>& out);

struct SimulatedRecording {
  std::string rig_path, plan_path, out_path;  // out: .glb or .gltf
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
  double reduction_tolerance_degrees = 0;                     // keyframe reduction on export (0 = every key)
  std::function<void(double take_seconds)> on_journal_flush;  // after every journal append
};

struct RecordingResult {
  std::string out_path, samples_path, journal_path;  // samples: "" unless --motion samples
  int keys = 0;
  double duration = 0;      // seconds
  double bind_seconds = 0;  // simulated seconds until the device was bound
  int keys_written = 0;
  double reduction_error_degrees = 0;
  std::vector<std::string> notes;
};

Result<RecordingResult> record_simulated_session(const SimulatedRecording& request);

// Recovers the takes of a journal left by a crash and exports them onto the rig's file.
Result<RecordingResult> recover_journal(const std::string& rig_path, const std::string& journal,
                                        const std::string& out_path);

}  // namespace tangible::app
