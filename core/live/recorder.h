// Recorder: the takes of a live session (keyframe takes and continuous takes), as plain data, plus an
// event stream that lets io/take_journal write every change to disk and replay it after a crash.
//
// Sections: TakeKey, Take -> RecorderEvent -> Recorder.
//
// A key stores the full local pose that the user saw: the local rotation of every joint and the local
// translation of every skeleton root (roots carry the user's root placement). Frames are those of
// core/rig/skeleton.h. Core never touches files: the app drains events (drain_events) at least once per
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
// interpolation of its kept neighbours within this bound (0 keeps every key). With the device's own error
// (< 0.2 degrees at the sample poses) the driven bones stay within 0.5 degrees of the plan.
inline constexpr double kDefaultKeyToleranceDegrees = 0.25;

enum class TakeMode : uint8_t { kKeyframe = 0, kContinuous = 1 };

struct TakeKey {
  double time = 0.0;                               // seconds from the take's start
  std::vector<Eigen::Quaterniond> rotations;       // #J local rotations (unit)
  std::vector<Eigen::Vector3d> root_translations;  // #roots local translations, Skeleton::roots() order
};

// A stretch of a continuous take without genuine device samples for longer than the interpolation between
// keys can be trusted (the link lost messages, a part was unplugged). Written to the export's extras.
struct TakeGap {
  double start = 0.0, end = 0.0;   // seconds from the take's start: the keys on either side
  std::vector<std::string> parts;  // plan labels of the parts that were silent ("J2", "S1")
};

struct Take {
  int id = -1;  // stable id (indices shift when takes are deleted; ids never do)
  std::string name;
  TakeMode mode = TakeMode::kContinuous;
  std::vector<TakeKey> keys;  // strictly increasing times
  std::vector<TakeGap> gaps;  // continuous takes: increasing, not overlapping
  double duration() const { return keys.empty() ? 0.0 : keys.back().time; }
};

// One change to the recorder. Replaying the events of a session in order rebuilds its takes exactly.
struct RecorderEvent {
  enum class Kind : uint8_t {
    kBeginTake = 1,   // take, name, mode
    kKeys = 2,        // take, keys: inserted by time (a key at an existing time replaces it)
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
  // joint_count #J and root_count (Skeleton::roots().size()) fix the size of every key.
  Recorder(int joint_count, int root_count);
  static Recorder for_skeleton(const Skeleton& skeleton);

  int joint_count() const { return joint_count_; }
  int root_count() const { return root_count_; }

  // Starts a take; returns its id. Fails when a take is already being recorded.
  Result<int> begin_take(const std::string& name, TakeMode mode);
  // Ends the current take (no-op when none).
  void end_take();
  bool recording() const { return current_ >= 0; }
  int current_take() const { return current_; }

  // Continuous mode: one sample per device frame; `time` seconds from the take's start, increasing.
  // Samples closer than min_interval to the previous one are skipped (the device rate caps the rate).
  // Keyframe mode: adds (or replaces) a key at `time` (the timeline cursor).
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

  double min_interval = 1.0 / 200.0;  // seconds; continuous samples closer than this are dropped

 private:
  Take* find(int take_id);
  bool apply(const RecorderEvent& e);
  void emit(RecorderEvent e);

  int joint_count_ = 0;
  int root_count_ = 0;
  int next_id_ = 0;
  int current_ = -1;
  std::vector<Take> takes_;
  std::vector<RecorderEvent> events_;
};

// Local pose of take `take` at `time` seconds: keys interpolated linearly (slerp for rotations, clamped to
// the first and last key), written into `rotations` (#J) and `root_translations` (#roots). For playback.
void sample_take(const Take& take, double time, std::vector<Eigen::Quaterniond>& rotations,
                 std::vector<Eigen::Vector3d>& root_translations);

}  // namespace tangible
