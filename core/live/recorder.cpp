#include "core/live/recorder.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/rig/transform.h"

namespace tangible {

namespace {
constexpr double kSameTime = 1e-9;  // seconds: keys closer than this are the same key

bool has_channel(const TakeKey& k, int joint) {
  if (joint == kWeightsChannel) return k.has_weights();
  return joint == kRootChannel ? k.has_roots() : k.rotation_of(joint) != nullptr;
}

// `into` at the same time as `k` (a channel key): k's channels overwrite into's, the others are kept.
void merge_key(TakeKey& into, const TakeKey& k) {
  if (!into.partial) {
    for (size_t i = 0; i < k.joints.size(); ++i) into.rotations[k.joints[i]] = k.rotations[i];
    if (!k.root_translations.empty()) into.root_translations = k.root_translations;
    if (!k.weights.empty()) into.weights = k.weights;
    return;
  }
  TakeKey m;
  m.time = into.time;
  m.partial = true;
  size_t a = 0, b = 0;
  while (a < into.joints.size() || b < k.joints.size()) {
    const bool take_b = a == into.joints.size() || (b < k.joints.size() && k.joints[b] <= into.joints[a]);
    if (take_b) {
      if (a < into.joints.size() && into.joints[a] == k.joints[b]) ++a;  // k's value wins
      m.joints.push_back(k.joints[b]);
      m.rotations.push_back(k.rotations[b++]);
    } else {
      m.joints.push_back(into.joints[a]);
      m.rotations.push_back(into.rotations[a++]);
    }
  }
  m.root_translations = k.root_translations.empty() ? into.root_translations : k.root_translations;
  m.weights = k.weights.empty() ? into.weights : k.weights;
  into = std::move(m);
}

}  // namespace

const Eigen::Quaterniond* TakeKey::rotation_of(int j) const {
  if (!partial) return j >= 0 && j < static_cast<int>(rotations.size()) ? &rotations[j] : nullptr;
  auto it = std::lower_bound(joints.begin(), joints.end(), j);
  if (it == joints.end() || *it != j) return nullptr;
  const size_t i = static_cast<size_t>(it - joints.begin());
  return i < rotations.size() ? &rotations[i] : nullptr;
}

std::vector<int> channel_keys(const Take& take, int joint) {
  std::vector<int> out;
  for (size_t k = 0; k < take.keys.size(); ++k)
    if (has_channel(take.keys[k], joint)) out.push_back(static_cast<int>(k));
  return out;
}

Recorder::Recorder(int joint_count, int root_count, int morph_count)
    : joint_count_(joint_count), root_count_(root_count), morph_count_(morph_count) {}

Recorder Recorder::for_skeleton(const Skeleton& skeleton, int morph_count) {
  return Recorder(skeleton.joint_count(), static_cast<int>(skeleton.roots().size()), morph_count);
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

bool Recorder::fits(const TakeKey& k) const {
  if (!std::isfinite(k.time)) return false;
  if (!k.weights.empty() && static_cast<int>(k.weights.size()) != morph_count_) return false;
  for (float w : k.weights)
    if (!std::isfinite(w)) return false;
  if (!k.partial)
    return k.joints.empty() && static_cast<int>(k.rotations.size()) == joint_count_ &&
           static_cast<int>(k.root_translations.size()) == root_count_;
  if (k.rotations.size() != k.joints.size()) return false;
  if (!k.root_translations.empty() && static_cast<int>(k.root_translations.size()) != root_count_) return false;
  if (k.joints.empty() && k.root_translations.empty() && k.weights.empty()) return false;  // of no channel
  for (size_t i = 0; i < k.joints.size(); ++i)
    if (k.joints[i] < 0 || k.joints[i] >= joint_count_ || (i > 0 && k.joints[i] <= k.joints[i - 1])) return false;
  return true;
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
      t.joint_count = joint_count_;
      t.root_count = root_count_;
      t.morph_count = morph_count_;
      takes_.push_back(std::move(t));
      next_id_ = std::max(next_id_, e.take + 1);
      current_ = e.take;
      return true;
    }
    case Kind::kKeys: {
      Take* t = find(e.take);
      if (!t) return false;
      for (const TakeKey& k : e.keys)
        if (!fits(k)) return false;
      for (const TakeKey& k : e.keys) {
        // Continuous keys come in time order (or nearly: channel keys of a bone without a part lag a frame
        // or two): search from the end.
        auto it = t->keys.end();
        while (it != t->keys.begin() && std::prev(it)->time >= k.time - kSameTime) --it;
        if (it != t->keys.end() && std::abs(it->time - k.time) <= kSameTime) {
          if (k.partial)
            merge_key(*it, k);
          else
            *it = k;
        } else {
          t->keys.insert(it, k);
        }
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
  if (morph_count_ > 0 && !pose.weights.empty()) {
    if (static_cast<int>(pose.weights.size()) != morph_count_)
      return Error{"recorder: pose has " + std::to_string(pose.weights.size()) + " morph weights, expected " +
                   std::to_string(morph_count_)};
    key.weights = pose.weights;
  }
  return add_key(std::move(key));
}

Status Recorder::add_key(TakeKey key) {
  if (current_ < 0) return Error{"recorder: no take is being recorded"};
  if (!std::isfinite(key.time) || key.time < 0) return Error{"recorder: key time must be finite and >= 0"};
  if (!fits(key))
    return Error{key.partial ? "recorder: channel key has joints out of order or range, or the wrong number of "
                               "rotations, roots or morph weights"
                             : "recorder: key has the wrong number of joints, roots or morph weights"};
  Take* t = find(current_);
  if (t->mode == TakeMode::kContinuous && !t->keys.empty()) {
    if (!key.partial) {
      if (key.time < t->keys.back().time) return Error{"recorder: continuous samples must come in time order"};
      if (key.time - t->keys.back().time < min_interval - 1e-6) return {};  // faster than the device rate
    } else {
      // No channel of the key may have a later key already.
      for (auto it = t->keys.rbegin(); it != t->keys.rend() && it->time > key.time + kSameTime; ++it) {
        if (!key.root_translations.empty() && it->has_roots())
          return Error{"recorder: continuous samples of the roots must come in time order"};
        if (key.has_weights() && it->has_weights())
          return Error{"recorder: continuous samples of the morph weights must come in time order"};
        for (int j : key.joints)
          if (it->rotation_of(j))
            return Error{"recorder: continuous samples of joint " + std::to_string(j) + " must come in time order"};
      }
    }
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
  if (!fits(key)) return Error{"recorder: key has the wrong number of joints, roots or morph weights"};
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
                 std::vector<Eigen::Vector3d>& root_translations, std::vector<float>* weights) {
  if (take.keys.empty()) return;
  const auto& keys = take.keys;
  int joints = take.joint_count, roots = take.root_count;
  if (joints == 0) {
    for (const TakeKey& k : keys) {
      if (!k.partial) {
        joints = static_cast<int>(k.rotations.size());
        roots = static_cast<int>(k.root_translations.size());
        break;
      }
      if (!k.joints.empty()) joints = std::max(joints, k.joints.back() + 1);
      roots = std::max(roots, static_cast<int>(k.root_translations.size()));
    }
    joints = std::max(joints, static_cast<int>(rotations.size()));
  }
  rotations.resize(joints, Eigen::Quaterniond::Identity());
  root_translations.resize(roots, Eigen::Vector3d::Zero());
  const int hi = static_cast<int>(std::lower_bound(keys.begin(), keys.end(), time,
                                                   [](const TakeKey& k, double t) { return k.time < t; }) -
                                  keys.begin());
  const int n = static_cast<int>(keys.size());
  // The channel's keys on either side of `time` (before: < hi, after: >= hi), -1 when none.
  auto bracket = [&](int channel, int& a, int& b) {
    a = hi - 1;
    while (a >= 0 && !has_channel(keys[a], channel)) --a;
    b = hi;
    while (b < n && !has_channel(keys[b], channel)) ++b;
    if (b >= n) b = -1;
  };
  auto weight = [&](int a, int b) { return (time - keys[a].time) / std::max(keys[b].time - keys[a].time, 1e-12); };
  for (int j = 0; j < joints; ++j) {
    int a = -1, b = -1;
    bracket(j, a, b);
    if (a < 0 && b < 0) continue;
    if (a < 0 || b < 0) {
      rotations[j] = *keys[a < 0 ? b : a].rotation_of(j);
      continue;
    }
    const Eigen::Quaterniond& qa = *keys[a].rotation_of(j);
    rotations[j] = qa.slerp(weight(a, b), quat_align(*keys[b].rotation_of(j), qa)).normalized();
  }
  if (weights) {
    int a = -1, b = -1;
    bracket(kWeightsChannel, a, b);
    if (a >= 0 || b >= 0) {
      const std::vector<float>& wa = keys[a < 0 ? b : a].weights;
      const std::vector<float>& wb = keys[b < 0 ? a : b].weights;
      const double u = a < 0 || b < 0 ? 0.0 : weight(a, b);
      weights->resize(wa.size());
      for (size_t m = 0; m < wa.size() && m < wb.size(); ++m)
        (*weights)[m] = static_cast<float>((1 - u) * wa[m] + u * wb[m]);
    }
  }
  int a = -1, b = -1;
  bracket(kRootChannel, a, b);
  if (a < 0 && b < 0) return;
  for (int r = 0; r < roots; ++r) {
    const size_t ur = static_cast<size_t>(r);
    if (a < 0 || b < 0) {
      const TakeKey& k = keys[a < 0 ? b : a];
      if (ur < k.root_translations.size()) root_translations[r] = k.root_translations[ur];
      continue;
    }
    if (ur >= keys[a].root_translations.size() || ur >= keys[b].root_translations.size()) continue;
    const double u = weight(a, b);
    root_translations[r] = (1 - u) * keys[a].root_translations[ur] + u * keys[b].root_translations[ur];
  }
}

}  // namespace tangible
