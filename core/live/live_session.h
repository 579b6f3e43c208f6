// LiveSession: the one live-session step that the window and `tangible record` both drive, once per host
// frame:
//   device frame (attached parts, newest DATA of each part)
//   -> binding (recomputed only when the attached tree changed)
//   -> calibrated joint angles of the parts whose DATA sequence number advanced (genuine new samples)
//   -> live pose (one forward-kinematics and skinning pass: LivePose)
//   -> recorder (continuous takes, channel keys: each driven bone is keyed at its own part's genuine DATA
//      samples, at the times the part's sample clock gives them, so that every key of a part is a distinct
//      DATA message of it; the bones filled in from the sample poses and the roots' translations are keyed
//      every frame period of the take, from every part's angles interpolated between its two genuine
//      samples around that time, once every part has sampled past it; a part silent for longer than
//      gap_seconds becomes a TakeGap naming it, and the filled bones get no key across it)
//   -> journal (the app's sink gets the recorder's events every journal_period seconds of take).
// Blend shapes: with a morph mapping set (core/device/morph_mapping.h), the binding accepts free joints
// (device_binding.h), and each step evaluates the mapping from its sources' newest angles into weights()
// (#M: free joints' and plan joints' calibrated angles, the sliders the caller set); while recording, a
// weights channel key is added at the newest genuine sample of a mapping source whenever one arrived
// (never from a part the mapping does not read: the weights keys are genuine samples of their sources).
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
#include "core/device/morph_mapping.h"
#include "core/device/plan.h"
#include "core/live/live_pose.h"
#include "core/live/recorder.h"
#include "core/live/sample_clock.h"
#include "core/rig/rig.h"
#include "core/rig/transform.h"

namespace tangible {

// A sample of a part older than its newest one, that the host also got (recovered from the next DATA
// message when its own was lost, or simply not yet taken by a caller that steps less often).
struct EarlierSample {
  double arrival = -1.0;  // host seconds: its arrival, or for a recovered sample its own time (the
                          // carrier's arrival minus the age the part measured between the two reads)
  std::array<double, 4> sensor_angles{};  // radians in [-pi, pi), before calibration
  bool recovered = false;
};

// The newest DATA message of one physical joint part, as the host last saw it.
struct PartSample {
  uint32_t id = 0;
  uint16_t data_seq = 0;                  // sequence number of that DATA message
  double arrival = -1.0;                  // host seconds it arrived
  std::array<double, 4> sensor_angles{};  // radians in [-pi, pi), before calibration
  // The decoder's counts for this part since the link came up (all message kinds): messages that arrived
  // (duplicates excluded) and messages it sent that never arrived (gaps in its sequence numbers). They let
  // a consumer that looks at only some of the samples still count what the link really lost.
  uint64_t messages = 0;
  uint64_t lost = 0;
  // The decoder's sample counts for this part (hw FrameDecoder): samples whose message arrived, samples
  // recovered from the next message, samples lost for good; and its longest interval between two
  // successive samples (seconds, measured on the decoder's clock: UI stalls do not count).
  uint64_t samples = 0, samples_recovered = 0, samples_lost = 0;
  double longest_gap = 0.0;
  uint64_t gaps = 0;  // intervals longer than 0.1 s between successive samples (device silences)
  // The part's samples just before the newest, oldest first (a few): step takes those newer than the
  // newest sample it took before, in order, each at its own time.
  std::vector<EarlierSample> earlier{};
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

// Link quality over the session, for the live view: what the link lost, from the decoder's per-part
// counts (PartSample::messages, ::lost), so it does not depend on how often the caller steps the session
// (the window steps once per display frame and skips the samples in between; those are not losses).
struct LinkQuality {
  uint64_t samples = 0;        // genuine new samples of bound joint parts the session took (recovered too)
  uint64_t received = 0;       // messages of bound joint parts that arrived since the session first saw them
  uint64_t lost = 0;           // messages they sent in that time that never arrived
  double worst_silence = 0.0;  // seconds: the longest time between two samples the session took (a caller
                               // stepping less often, the window once per display frame, makes it longer)
  double received_fraction() const {
    return received + lost == 0 ? 1.0 : static_cast<double>(received) / static_cast<double>(received + lost);
  }
  // Samples of bound joint parts by the decoder's counts since the session first saw them: sent (arrived
  // + recovered + lost), recovered from the next message, lost for good; the longest interval between two
  // successive samples of one part and the count of those longer than 0.1 s, from the decoder (device
  // gaps only: what the window shows instead of worst_silence).
  uint64_t samples_sent = 0, samples_recovered = 0, samples_lost = 0;
  double longest_device_gap = 0.0;
  uint64_t device_gaps = 0;
  double sample_fraction() const {
    return samples_sent == 0 ? 1.0 : 1.0 - static_cast<double>(samples_lost) / static_cast<double>(samples_sent);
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
  // is a sample (at most one full key per frame period).
  bool step_virtual(double time, std::span<const JointAngles> part_angles);

  // Recording (continuous takes are filled by step; keyframe takes by the caller through recorder()).
  // begin_take fails when the device is not bound (or, virtual, when nothing drives it); a plan without
  // joint parts (a character with only blend shapes) records when free joints are bound.
  Result<int> begin_take(const std::string& name, double time, bool virtual_device = false);
  // Ends the take: a silence at its end longer than gap_seconds becomes a gap; flushes the journal.
  Status end_take(double time);
  // The sink gets every batch of recorder events (journal); called every journal_period of take time and
  // at the end of a take. Its error is returned by step's caller through last_error().
  std::function<Status(std::vector<RecorderEvent>)> journal_sink;
  Status flush_journal();

  // The mapping of joint angles to blend shapes (nullptr: none, weights() stays at the defaults); it must
  // outlive the session or be reset. Errors: check_morph_mapping's on the rig and plan (the mapping is
  // not set). Rebinds at the next step (free joints are accepted only with a mapping).
  Status set_morph_mapping(const MorphMapping* mapping);
  // Free joints without a mapping here: the binding accepts them and their angles are read
  // (free_joint_angles) for a caller that evaluates the mapping itself (the window) and keys the weights.
  void set_accept_free_joints(bool accept);
  // Calibrated angles of the bound free joints, newest, in DeviceBinding::free_joints order (radians).
  const std::vector<JointAngles>& free_joint_angles() const { return free_angles_; }
  // #M morph weights in channel order: the defaults, the driven channels from the mapping.
  const std::vector<float>& weights() const { return weights_; }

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
  // Per plan part, the DATA sequence number of its newest key (-1: none yet) and the keys of its driven
  // bone in the current (or last) device take; for tests that check that every key of a part is a
  // distinct DATA message of it.
  const std::vector<int>& last_key_sequences() const { return last_key_seq_; }
  const std::vector<uint64_t>& part_keys() const { return part_keys_; }
  const std::string& last_error() const { return error_; }
  const LiveSessionOptions& options() const { return options_; }

 private:
  LiveSession(const Rig& rig, const Plan& plan, Recorder& recorder, LiveSessionOptions options,
              LivePose live);
  void rebind_if_changed(const std::vector<PhysicalPart>& parts);
  void record_sample(size_t part);  // the channel key of a part's new genuine sample
  bool record_fill_keys();          // the filled bones' keys now known; whether any was made
  void journal_if_due(double take_time);
  // Evaluates the mapping into weights_ from the newest angles; while recording a device take, keys them at
  // take time `key_time` (seconds) when it is later than the weights' newest key.
  void update_weights(bool recording, double key_time);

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

  // Per plan part (joints only): newest sample and the recent genuine ones.
  struct TimedAngles {
    double time = 0.0;  // estimated sample time, host seconds
    JointAngles angles;  // calibrated
  };
  struct PartTrack {
    uint32_t id = 0;
    bool heard = false;
    uint16_t seq = 0;
    double sample_time = 0.0;          // estimated, host seconds
    std::vector<TimedAngles> history;  // the newest kHistory genuine samples, oldest first
    double keyed_to = 0.0;             // take seconds of the newest key of its bone (0 at the take's start)
    bool counted = false;              // messages_seen/lost_seen hold the decoder's counts last seen
    uint64_t messages_seen = 0, lost_seen = 0;
    uint64_t sent_seen = 0, recovered_seen = 0, samples_lost_seen = 0, gaps_seen = 0;
    double arrival = -1.0;  // host seconds of the newest sample taken (arrival or a recovered one's own time)
    SampleClock clock;
  };
  // The angles of a part at host time `time`, between its two genuine samples around it (false when its
  // history does not reach that far or they are more than gap_seconds apart).
  bool angles_at(const PartTrack& track, double time, JointAngles& out) const;
  // Adds to quality_ the messages of a bound joint part that arrived or were lost since its last frame.
  void count_link(PartTrack& track, const PartSample& sample);
  // Takes one new sample of plan part `i` (arrival: host seconds, or a recovered sample's own time).
  void take_sample(size_t i, double arrival, const std::array<double, 4>& sensor_angles,
                   const DeviceCalibration& calibration, bool recording);

  std::vector<int> driven_;        // #parts: index into Retarget::bones of the part's bone, -1 none
  std::vector<bool> is_root_;      // #J
  std::vector<int> filled_;        // joints no part drives, increasing (keyed on the take's frame grid)
  std::vector<JointAngles> key_angles_;  // #parts scratch: the angles at a filled key's time
  std::vector<PartTrack> tracks_;
  std::vector<int> last_key_seq_;
  std::vector<uint64_t> part_keys_;
  LinkQuality quality_;
  double next_fill_ = 0.0;  // take seconds of the next filled key

  // Blend shapes.
  const MorphMapping* mapping_ = nullptr;
  bool accept_free_joints_ = false;
  std::vector<float> weights_;                 // #M
  std::vector<JointAngles> source_angles_;     // #sources scratch
  std::vector<PartTrack> free_tracks_;         // one per binding_.free_joints, same order
  SampleClockOptions clock_options_;           // of every part's sample clock
  std::vector<JointAngles> free_angles_;       // calibrated, newest, same order
  std::vector<char> fresh_, free_fresh_;       // per plan part / free joint: a new sample in this step
  // Host seconds of the newest new sample (this step) of a mapping source; -1 when none had one.
  double newest_fresh_source_time() const;
  double weights_keyed_to_ = -1.0;             // take seconds of the newest weights key, -1 none

  double take_start_ = 0.0;      // host seconds
  double last_key_time_ = -1.0;  // take seconds of the newest virtual-device (full) key, -1 none
  double last_flush_ = 0.0;      // take seconds
  bool virtual_take_ = false;
  std::string error_;
};

}  // namespace tangible
