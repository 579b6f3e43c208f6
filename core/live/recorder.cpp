#include "core/live/recorder.h"

#include <algorithm>
#include <cmath>

#include "core/rig/transform.h"

namespace tangible {

namespace {
constexpr double kSameTime = 1e-9;  // seconds: keys closer than this are the same key
}

Recorder::Recorder(int joint_count, int root_count) : joint_count_(joint_count), root_count_(root_count) {}

Recorder Recorder::for_skeleton(const Skeleton& skeleton) {
  return Recorder(skeleton.joint_count(), static_cast<int>(skeleton.roots().size()));
}

Take* Recorder::find(int take_id) {
  for (Take& t : takes_)
    if (t.id == take_id) return &t;
  return nullptr;
}

const Take* Recorder::find_take(int take_id) const {
  for (const Take& t : takes_)
    if (t.id == take_id) return &t;
  return nullptr;
}

void Recorder::emit(RecorderEvent e) {
  if (e.kind == RecorderEvent::Kind::kKeys && !events_.empty()) {
    RecorderEvent& last = events_.back();
    if (last.kind == RecorderEvent::Kind::kKeys && last.take == e.take) {
      for (TakeKey& k : e.keys) last.keys.push_back(std::move(k));
      return;
    }
  }
  events_.push_back(std::move(e));
}

bool Recorder::apply(const RecorderEvent& e) {
  using Kind = RecorderEvent::Kind;
  switch (e.kind) {
    case Kind::kBeginTake: {
      if (find(e.take)) return false;
      Take t;
      t.id = e.take;
      t.name = e.name;
      t.mode = e.mode;
      takes_.push_back(std::move(t));
      next_id_ = std::max(next_id_, e.take + 1);
      current_ = e.take;
      return true;
    }
    case Kind::kKeys: {
      Take* t = find(e.take);
      if (!t) return false;
      for (const TakeKey& k : e.keys) {
        if (static_cast<int>(k.rotations.size()) != joint_count_ ||
            static_cast<int>(k.root_translations.size()) != root_count_ || !std::isfinite(k.time))
          return false;
        auto it = std::lower_bound(t->keys.begin(), t->keys.end(), k.time,
                                   [](const TakeKey& a, double time) { return a.time < time - kSameTime; });
        if (it != t->keys.end() && std::abs(it->time - k.time) <= kSameTime)
          *it = k;
        else
          t->keys.insert(it, k);
      }
      return true;
    }
    case Kind::kEndTake:
      if (current_ == e.take) current_ = -1;
      return find(e.take) != nullptr;
    case Kind::kRenameTake: {
      Take* t = find(e.take);
      if (!t) return false;
      t->name = e.name;
      return true;
    }
    case Kind::kDeleteKey: {
      Take* t = find(e.take);
      if (!t || e.key < 0 || e.key >= static_cast<int>(t->keys.size())) return false;
      t->keys.erase(t->keys.begin() + e.key);
      return true;
    }
    case Kind::kGap: {
      Take* t = find(e.take);
      if (!t || !std::isfinite(e.gap.start) || !std::isfinite(e.gap.end) || e.gap.end < e.gap.start) return false;
      t->gaps.push_back(e.gap);
      return true;
    }
    case Kind::kDeleteTake: {
      auto it = std::find_if(takes_.begin(), takes_.end(), [&](const Take& t) { return t.id == e.take; });
      if (it == takes_.end()) return false;
      takes_.erase(it);
      if (current_ == e.take) current_ = -1;
      return true;
    }
  }
  return false;
}

Result<int> Recorder::begin_take(const std::string& name, TakeMode mode) {
  if (current_ >= 0) return Error{"recorder: take " + std::to_string(current_) + " is still being recorded"};
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kBeginTake;
  e.take = next_id_;
  e.name = name.empty() ? "take" + std::to_string(next_id_ + 1) : name;
  e.mode = mode;
  apply(e);
  emit(std::move(e));
  return current_;
}

void Recorder::end_take() {
  if (current_ < 0) return;
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kEndTake;
  e.take = current_;
  apply(e);
  emit(std::move(e));
}

Status Recorder::add_key(double time, const Pose& pose, const std::vector<int>& roots) {
  if (static_cast<int>(pose.local.size()) != joint_count_)
    return Error{"recorder: pose has " + std::to_string(pose.local.size()) + " joints, expected " +
                 std::to_string(joint_count_)};
  if (static_cast<int>(roots.size()) != root_count_)
    return Error{"recorder: " + std::to_string(roots.size()) + " roots given, expected " +
                 std::to_string(root_count_)};
  TakeKey key;
  key.time = time;
  key.rotations.resize(joint_count_);
  for (int j = 0; j < joint_count_; ++j) key.rotations[j] = pose.local[j].rotation;
  key.root_translations.resize(root_count_);
  for (int r = 0; r < root_count_; ++r) {
    if (roots[r] < 0 || roots[r] >= joint_count_) return Error{"recorder: root index out of range"};
    key.root_translations[r] = pose.local[roots[r]].translation;
  }
  return add_key(std::move(key));
}

Status Recorder::add_key(TakeKey key) {
  if (current_ < 0) return Error{"recorder: no take is being recorded"};
  if (static_cast<int>(key.rotations.size()) != joint_count_ ||
      static_cast<int>(key.root_translations.size()) != root_count_)
    return Error{"recorder: key has the wrong number of joints or roots"};
  if (!std::isfinite(key.time) || key.time < 0) return Error{"recorder: key time must be finite and >= 0"};
  Take* t = find(current_);
  if (t->mode == TakeMode::kContinuous && !t->keys.empty()) {
    if (key.time < t->keys.back().time) return Error{"recorder: continuous samples must come in time order"};
    if (key.time - t->keys.back().time < min_interval - 1e-6) return {};  // faster than the device rate
  }
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kKeys;
  e.take = current_;
  e.keys.push_back(std::move(key));
  apply(e);
  emit(std::move(e));
  return {};
}

Status Recorder::add_gap(TakeGap gap) {
  if (current_ < 0) return Error{"recorder: no take is being recorded"};
  if (!std::isfinite(gap.start) || !std::isfinite(gap.end) || gap.end < gap.start)
    return Error{"recorder: a gap must end after it starts"};
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kGap;
  e.take = current_;
  e.gap = std::move(gap);
  apply(e);
  emit(std::move(e));
  return {};
}

Status Recorder::insert_key(int take_id, TakeKey key) {
  const Take* t = find_take(take_id);
  if (!t) return Error{"recorder: no take " + std::to_string(take_id)};
  if (take_id == current_) return add_key(std::move(key));
  if (t->mode != TakeMode::kKeyframe) return Error{"recorder: keys can be inserted into keyframe takes only"};
  if (static_cast<int>(key.rotations.size()) != joint_count_ ||
      static_cast<int>(key.root_translations.size()) != root_count_)
    return Error{"recorder: key has the wrong number of joints or roots"};
  if (!std::isfinite(key.time) || key.time < 0) return Error{"recorder: key time must be finite and >= 0"};
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kKeys;
  e.take = take_id;
  e.keys.push_back(std::move(key));
  apply(e);
  emit(std::move(e));
  return {};
}

Status Recorder::delete_key(int take_id, int key_index) {
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kDeleteKey;
  e.take = take_id;
  e.key = key_index;
  if (!apply(e))
    return Error{"recorder: take " + std::to_string(take_id) + " has no key " + std::to_string(key_index)};
  emit(std::move(e));
  return {};
}

Status Recorder::rename_take(int take_id, const std::string& name) {
  if (name.empty()) return Error{"recorder: a take's name cannot be empty"};
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kRenameTake;
  e.take = take_id;
  e.name = name;
  if (!apply(e)) return Error{"recorder: no take " + std::to_string(take_id)};
  emit(std::move(e));
  return {};
}

Status Recorder::delete_take(int take_id) {
  RecorderEvent e;
  e.kind = RecorderEvent::Kind::kDeleteTake;
  e.take = take_id;
  if (!apply(e)) return Error{"recorder: no take " + std::to_string(take_id)};
  emit(std::move(e));
  return {};
}

std::vector<RecorderEvent> Recorder::drain_events() {
  std::vector<RecorderEvent> out;
  out.swap(events_);
  return out;
}

void Recorder::replay(const std::vector<RecorderEvent>& events, int* skipped) {
  int bad = 0;
  for (const RecorderEvent& e : events) bad += !apply(e);
  current_ = -1;  // a take left open by a crash is closed: recording resumes in a new take
  if (skipped) *skipped = bad;
}

std::vector<RecorderEvent> Recorder::snapshot() const {
  std::vector<RecorderEvent> out;
  for (const Take& t : takes_) {
    RecorderEvent b;
    b.kind = RecorderEvent::Kind::kBeginTake;
    b.take = t.id;
    b.name = t.name;
    b.mode = t.mode;
    out.push_back(std::move(b));
    if (!t.keys.empty()) {
      RecorderEvent k;
      k.kind = RecorderEvent::Kind::kKeys;
      k.take = t.id;
      k.keys = t.keys;
      out.push_back(std::move(k));
    }
    for (const TakeGap& g : t.gaps) {
      RecorderEvent e;
      e.kind = RecorderEvent::Kind::kGap;
      e.take = t.id;
      e.gap = g;
      out.push_back(std::move(e));
    }
    if (t.id != current_) {
      RecorderEvent e;
      e.kind = RecorderEvent::Kind::kEndTake;
      e.take = t.id;
      out.push_back(std::move(e));
    }
  }
  return out;
}

void sample_take(const Take& take, double time, std::vector<Eigen::Quaterniond>& rotations,
                 std::vector<Eigen::Vector3d>& root_translations) {
  if (take.keys.empty()) return;
  const auto& keys = take.keys;
  size_t hi = std::lower_bound(keys.begin(), keys.end(), time,
                               [](const TakeKey& k, double t) { return k.time < t; }) -
              keys.begin();
  if (hi == 0 || hi >= keys.size()) {
    const TakeKey& k = hi == 0 ? keys.front() : keys.back();
    rotations = k.rotations;
    root_translations = k.root_translations;
    return;
  }
  const TakeKey& a = keys[hi - 1];
  const TakeKey& b = keys[hi];
  const double u = (time - a.time) / std::max(b.time - a.time, 1e-12);
  rotations.resize(a.rotations.size());
  for (size_t j = 0; j < a.rotations.size(); ++j)
    rotations[j] = a.rotations[j].slerp(u, quat_align(b.rotations[j], a.rotations[j])).normalized();
  root_translations.resize(a.root_translations.size());
  for (size_t r = 0; r < a.root_translations.size(); ++r)
    root_translations[r] = (1 - u) * a.root_translations[r] + u * b.root_translations[r];
}

}  // namespace tangible
