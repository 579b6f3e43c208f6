// Recorder: the takes of a live session (keyframe takes and continuous takes), as plain data, plus an
// event stream that lets io/take_journal write every change to disk and replay it after a crash.
//
// Sections: TakeKey, Take -> RecorderEvent -> Recorder.
//
// A full key stores the full local pose that the user saw: the local rotation of every joint, the local
// translation of every skeleton root (roots carry the user's root placement) and, on a rig with blend shapes,
// every morph weight (core/rig/morph_targets.h). A channel key (partial) stores
// only some channels at its time: the device's continuous takes key each driven bone at its own part's
// genuine DATA samples and the other bones at their own times (core/live/live_session.h, docs/takes.md),
// so that every channel is keyed at the times its data is known. Frames are those of core/rig/skeleton.h. Core never touches files: the app drains events (drain_events) at least once per
// second and hands them to the journal writer; recovery reads the events back and calls replay.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rig/pose.h"
#include "core/common/result.h"
#include "core/rig/skeleton.h"

namespace tangible {

// Default keyframe reduction of exported takes, degrees: every dropped key is reproduced by the linear
// interpolation of its channel's kept neighbours within this bound (0 keeps every key). The driven bones'
// own error at the sample poses is under 0.05 degrees on a clean link and up to about 0.4 over a lossy one
// (corrupt=1%,drop=1%: a part silent for 100-200 ms around a sample time, bridged by the interpolation),
// so with this bound they stay within 0.5 degrees of the plan (docs/takes.md). 0.25 left 0.02 degrees of
// margin on the worst corpus rig; 0.1 still writes 15 to 40 times fewer bytes than every key.
inline constexpr double kDefaultKeyToleranceDegrees = 0.1;

enum class TakeMode : uint8_t { kKeyframe = 0, kContinuous = 1 };

struct TakeKey {
  double time = 0.0;                               // seconds from the take's start
  std::vector<Eigen::Quaterniond> rotations;       // full: #J local rotations (unit); partial: #joints
  std::vector<Eigen::Vector3d> root_translations;  // #roots local translations, Skeleton::roots() order;
                                                   // a partial key may leave it empty (no root channel)
  // #M morph weights in channel order (core/rig/morph_targets.h), or empty: the key holds no weights. The
  // weights are one channel: a key holds all of them or none. Full keys of a rig with blend shapes hold them.
  std::vector<float> weights;
  // false: a full key (every channel). true: a channel key holding the rotations of `joints` only
  // (strictly increasing joint indices; rotations[i] is joints[i]'s), the roots' translations when
  // root_translations is not empty and the weights when weights is not empty.
  bool partial = false;
  std::vector<int> joints;

  // The key's rotation of joint j, nullptr when it does not key that channel.
  const Eigen::Quaterniond* rotation_of(int j) const;
  bool has_roots() const { return !partial || !root_translations.empty(); }
  bool has_weights() const { return !weights.empty(); }
};

// A stretch of a continuous take without genuine device samples for longer than the interpolation between
// keys can be trusted (the link lost messages, a part was unplugged). Written to the export's extras.
struct TakeGap {
  double start = 0.0, end = 0.0;   // seconds from the take's start: the part's genuine samples on either side
  std::vector<std::string> parts;  // plan labels of the parts that were silent ("J2", "S1")
};

struct Take {
  int id = -1;  // stable id (indices shift when takes are deleted; ids never do)
  std::string name;
  TakeMode mode = TakeMode::kContinuous;
  int joint_count = 0, root_count = 0;  // #J and #roots of its keys (set by the Recorder; 0: from the keys)
  int morph_count = 0;                  // #M weights of its keys that hold weights (0: the rig has none)
  std::vector<TakeKey> keys;  // strictly increasing times (full keys, channel keys, or both)
  std::vector<TakeGap> gaps;  // continuous takes: in the order found; one per silent part, so gaps of
                              // different parts may overlap
  double duration() const { return keys.empty() ? 0.0 : keys.back().time; }
};

// Keys of one channel: indices into take.keys of the keys holding joint j's rotation (joint >= 0) or
// the roots' translations (joint == kRootChannel) or the morph weights (joint == kWeightsChannel), in time order.
inline constexpr int kRootChannel = -1;
inline constexpr int kWeightsChannel = -2;
std::vector<int> channel_keys(const Take& take, int joint);

// One change to the recorder. Replaying the events of a session in order rebuilds its takes exactly.
struct RecorderEvent {
  enum class Kind : uint8_t {
    kBeginTake = 1,   // take, name, mode
    kKeys = 2,        // take, keys: inserted by time (a full key at an existing time replaces it, a
                      // channel key overwrites its channels of the key there)
    kEndTake = 3,     // take
    kRenameTake = 4,  // take, name
    kDeleteKey = 5,   // take, key (index)
    kDeleteTake = 6,  // take
    kGap = 7,         // take, gap
  };
  Kind kind = Kind::kBeginTake;
  int take = -1;
  std::string name;
  TakeMode mode = TakeMode::kContinuous;
  int key = -1;
  std::vector<TakeKey> keys;
  TakeGap gap;
};

class Recorder {
 public:
  // joint_count #J, root_count (Skeleton::roots().size()) and morph_count #M (the rig's morph channels,
  // SkinnedMesh::morph_channel_count()) fix the size of every key; full keys hold #M weights when #M > 0.
  Recorder(int joint_count, int root_count, int morph_count = 0);
  static Recorder for_skeleton(const Skeleton& skeleton, int morph_count = 0);

  int joint_count() const { return joint_count_; }
  int root_count() const { return root_count_; }
  int morph_count() const { return morph_count_; }

  // Starts a take; returns its id. Fails when a take is already being recorded.
  Result<int> begin_take(const std::string& name, TakeMode mode);
  // Ends the current take (no-op when none).
  void end_take();
  bool recording() const { return current_ >= 0; }
  int current_take() const { return current_; }

  // Continuous mode: full keys, one sample per device frame; `time` seconds from the take's start,
  // increasing; full keys closer than min_interval to the previous key are skipped (the device rate caps
  // the rate). Channel keys (partial): each channel's keys in time order (a key of a channel earlier than
  // that channel's newest key is an error), every one kept.
  // Keyframe mode: adds (or replaces) a key at `time` (the timeline cursor).
  // From a pose: its rotations, its roots' translations and, when #M > 0, pose.weights (#M; empty: none).
  Status add_key(double time, const Pose& pose, const std::vector<int>& roots);
  Status add_key(TakeKey key);
  // Continuous mode: records a gap in the samples of the take being recorded (times in take seconds).
  Status add_gap(TakeGap gap);

  // Keyframe editing of a take that is not being recorded: adds (or replaces) a key at key.time.
  Status insert_key(int take_id, TakeKey key);
  Status delete_key(int take_id, int key_index);
  Status rename_take(int take_id, const std::string& name);
  Status delete_take(int take_id);

  const std::vector<Take>& takes() const { return takes_; }
  const Take* find_take(int take_id) const;

  // The events since the last drain, in order (for the journal). Consecutive continuous keys are batched.
  std::vector<RecorderEvent> drain_events();
  bool has_pending_events() const { return !events_.empty(); }

  // Rebuilds takes from journaled events (applied on top of the current state, events are not re-emitted).
  // Events that do not apply (unknown take, bad key size) are skipped and counted in *skipped. A take left
  // open (the crash happened while recording) is closed.
  void replay(const std::vector<RecorderEvent>& events, int* skipped = nullptr);

  // Events that rebuild the current state from nothing (to start a fresh journal after recovery).
  std::vector<RecorderEvent> snapshot() const;

  double min_interval = 1.0 / 200.0;  // seconds; continuous full keys closer than this are dropped

 private:
  Take* find(int take_id);
  bool fits(const TakeKey& k) const;  // sizes and indices match the skeleton, finite time
  bool apply(const RecorderEvent& e);
  void emit(RecorderEvent e);

  int joint_count_ = 0;
  int root_count_ = 0;
  int morph_count_ = 0;
  int next_id_ = 0;
  int current_ = -1;
  std::vector<Take> takes_;
  std::vector<RecorderEvent> events_;
};

// Local pose of take `take` at `time` seconds: each channel's keys interpolated linearly (slerp for
// rotations, clamped to the channel's first and last key), written into `rotations` (#J) and
// `root_translations` (#roots) and, when `weights` is given and the take has weights, `weights` (#M, lerped
// and clamped the same way); a channel without keys keeps the value passed in (identity / zero when the
// vectors come empty). For playback.
void sample_take(const Take& take, double time, std::vector<Eigen::Quaterniond>& rotations,
                 std::vector<Eigen::Vector3d>& root_translations, std::vector<float>* weights = nullptr);

}  // namespace tangible
