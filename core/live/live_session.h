// LiveSession: the one live-session step that the window and `tangible record` both drive, once per host
// frame:
//   device frame (attached parts, newest DATA of each part)
//   -> binding (recomputed only when the attached tree changed)
//   -> calibrated joint angles of the parts whose DATA sequence number advanced (genuine new samples)
//   -> live pose (one forward-kinematics and skinning pass: LivePose)
//   -> recorder (continuous takes: a key only when every bound joint part sent a new sample since the
//      previous key, timed by the parts' sample clocks; the parts sample unsynchronised, so the key is
//      made at the earliest of their newest sample times, each later part's angles interpolated between
//      its two genuine samples around that time; silences longer than gap_seconds become TakeGaps)
//   -> journal (the app's sink gets the recorder's events every journal_period seconds of take).
// Pure: the app converts hw::DeviceState into a DeviceFrame and owns the journal file.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/calibration.h"
#include "core/device/device_binding.h"
#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/live/live_pose.h"
#include "core/live/recorder.h"
#include "core/live/sample_clock.h"
#include "core/rig/rig.h"
#include "core/rig/transform.h"

namespace tangible {

// The newest DATA message of one physical joint part, as the host last saw it.
struct PartSample {
  uint32_t id = 0;
  uint16_t data_seq = 0;                  // sequence number of that DATA message
  double arrival = -1.0;                  // host seconds it arrived
  std::array<double, 4> sensor_angles{};  // radians in [-pi, pi), before calibration
};

// What the host knows about the device at one moment (the app fills it from hw::DeviceState).
struct DeviceFrame {
  double time = 0.0;  // host seconds
  bool connected = false;
  std::vector<PhysicalPart> parts;  // attached parts (binding input)
  std::vector<PartSample> samples;  // joint parts that ever sent DATA, any order
};

struct LiveSessionOptions {
  double frame_period = 0.02;    // seconds between two DATA messages of a part (firmware's definition)
  double poll_period = 0.005;    // seconds between two host polls
  double gap_seconds = 0.1;      // longer silences of a part are recorded as TakeGaps
  double journal_period = 0.25;  // seconds of take between two journal flushes
  std::string method;            // pose interpolator ("" = default)
};

// Link quality over the session, for the live view.
struct LinkQuality {
  uint64_t samples = 0;        // genuine new samples of bound joint parts
  uint64_t missed = 0;         // samples expected at the frame period that did not come
  double worst_silence = 0.0;  // seconds: the longest silence of a bound joint part so far
  double received_fraction() const {
    return samples + missed == 0 ? 1.0 : static_cast<double>(samples) / static_cast<double>(samples + missed);
  }
};

class LiveSession {
 public:
  // rig, plan and recorder (the character's takes, Recorder::for_skeleton(rig.skeleton)) must outlive the
  // session. Errors: LivePose::create's, a recorder of another skeleton size.
  static Result<std::unique_ptr<LiveSession>> create(const Rig& rig, const Plan& plan, Recorder& recorder,
                                                     LiveSessionOptions options = {});

  // One host frame from a device. Rebinds when the attached tree differs from the previous frame's,
  // takes the genuine new samples, updates the live pose when any arrived and, while recording, adds the
  // key and gaps. Returns whether the live pose changed.
  bool step(const DeviceFrame& frame, const DeviceCalibration& calibration);
  // One frame from the virtual device (sliders): model angles of every plan part (#parts). Every frame
  // is a sample (at most one key per frame period).
  bool step_virtual(double time, std::span<const JointAngles> part_angles);

  // Recording (continuous takes are filled by step; keyframe takes by the caller through recorder()).
  // begin_take fails when the device is not bound (or, virtual, when nothing drives it).
  Result<int> begin_take(const std::string& name, double time, bool virtual_device = false);
  // Ends the take: a silence at its end longer than gap_seconds becomes a gap; flushes the journal.
  Status end_take(double time);
  // The sink gets every batch of recorder events (journal); called every journal_period of take time and
  // at the end of a take. Its error is returned by step's caller through last_error().
  std::function<Status(std::vector<RecorderEvent>)> journal_sink;
  Status flush_journal();

  void set_root_placement(const Trs& placement) { root_placement_ = placement; }
  const Trs& root_placement() const { return root_placement_; }

  const DeviceBinding& binding() const { return binding_; }
  bool bound() const { return binding_.bound; }
  int rebinds() const { return rebinds_; }  // binding computations so far
  const LivePose& live() const { return *live_; }
  const std::vector<JointAngles>& angles() const { return angles_; }  // #parts, calibrated, newest
  Recorder& recorder() { return *recorder_; }
  const Recorder& recorder() const { return *recorder_; }
  const LinkQuality& link_quality() const { return quality_; }
  // Per bound joint part (plan index), the DATA sequence number used by the newest key; for tests that
  // check that every key carries a distinct message of every part.
  const std::vector<int>& last_key_sequences() const { return last_key_seq_; }
  const std::string& last_error() const { return error_; }
  const LiveSessionOptions& options() const { return options_; }

 private:
  LiveSession(const Rig& rig, const Plan& plan, Recorder& recorder, LiveSessionOptions options,
              LivePose live);
  void rebind_if_changed(const std::vector<PhysicalPart>& parts);
  void record_key(double sample_time);
  void journal_if_due(double take_time);

  const Rig* rig_ = nullptr;
  const Plan* plan_ = nullptr;
  LiveSessionOptions options_;
  std::optional<LivePose> live_;
  Recorder* recorder_ = nullptr;
  DeviceBinding binding_;
  std::vector<PhysicalPart> bound_parts_;  // the tree the binding was computed for
  bool have_tree_ = false;
  int rebinds_ = 0;
  Trs root_placement_;
  std::vector<JointAngles> angles_;  // #parts

  // Per plan part (joints only): newest sample.
  struct PartTrack {
    uint32_t id = 0;
    bool heard = false;
    uint16_t seq = 0;
    double sample_time = 0.0;  // estimated, host seconds
    bool fresh = false;        // a sample since the previous key
    double fresh_time = 0.0;   // sample time of the oldest unused sample since the previous key
    double previous_time = -1.0;  // sample time of the sample before the newest one (-1: none)
    JointAngles previous;         // its calibrated angles
    SampleClock clock;
  };
  std::vector<JointAngles> key_angles_;  // #parts scratch: the angles at a key's time
  std::vector<PartTrack> tracks_;
  std::vector<int> last_key_seq_;
  LinkQuality quality_;

  double take_start_ = 0.0;      // host seconds
  double last_key_time_ = -1.0;  // take seconds of the newest key, -1 none
  double last_flush_ = 0.0;      // take seconds
  bool virtual_take_ = false;
  std::string error_;
};

}  // namespace tangible
