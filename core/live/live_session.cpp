#include "core/live/live_session.h"

#include <algorithm>
#include <cmath>

namespace tangible {

namespace {

bool same_part(const PhysicalPart& a, const PhysicalPart& b) {
  return a.id == b.id && a.type_known == b.type_known && a.kind == b.kind &&
         a.splitter_type == b.splitter_type && a.parent == b.parent && a.port == b.port;
}

bool same_tree(const std::vector<PhysicalPart>& a, const std::vector<PhysicalPart>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), same_part);
}

constexpr size_t kHistory = 16;  // genuine samples kept per part: 320 ms at 50 Hz, more than gap_seconds

JointAngles lerp_angles(const JointAngles& a, const JointAngles& b, double s) {
  return {wrap_angle(a.twist1 + s * wrap_angle(b.twist1 - a.twist1)),
          wrap_angle(a.bend_a + s * wrap_angle(b.bend_a - a.bend_a)),
          wrap_angle(a.bend_b + s * wrap_angle(b.bend_b - a.bend_b)),
          wrap_angle(a.twist2 + s * wrap_angle(b.twist2 - a.twist2))};
}

}  // namespace

LiveSession::LiveSession(const Rig& rig, const Plan& plan, Recorder& recorder, LiveSessionOptions options,
                         LivePose live)
    : rig_(&rig), plan_(&plan), options_(std::move(options)), live_(std::move(live)), recorder_(&recorder) {
  recorder_->min_interval = 0.5 * options_.frame_period;
  angles_.assign(plan.parts.size(), JointAngles{});
  SampleClockOptions clock;
  clock.period = options_.frame_period;
  clock.latency = 0.5 * options_.poll_period;  // the earliest answers were formed in the poll period before
  clock.resync_after = options_.gap_seconds;
  clock_options_ = clock;
  PartTrack track;
  track.clock = SampleClock(clock);
  tracks_.assign(plan.parts.size(), track);
  last_key_seq_.assign(plan.parts.size(), -1);
  part_keys_.assign(plan.parts.size(), 0);
  const Retarget& r = live_->retarget();
  driven_.assign(plan.parts.size(), -1);
  for (size_t d = 0; d < r.parts.size(); ++d) driven_[r.parts[d]] = static_cast<int>(d);
  const int joints = rig.skeleton.joint_count();
  is_root_.assign(joints, false);
  for (int root : live_->roots()) is_root_[root] = true;
  std::vector<bool> driven_bone(joints, false);
  for (int b : r.bones) driven_bone[b] = true;
  for (int j = 0; j < joints; ++j)
    if (!driven_bone[j]) filled_.push_back(j);
  weights_ = default_morph_weights(rig.mesh.morphs);
}

Result<std::unique_ptr<LiveSession>> LiveSession::create(const Rig& rig, const Plan& plan, Recorder& recorder,
                                                         LiveSessionOptions options) {
  if (recorder.joint_count() != rig.skeleton.joint_count() ||
      recorder.root_count() != static_cast<int>(rig.skeleton.roots().size()))
    return Error{"live session: the recorder was made for another skeleton"};
  if (recorder.morph_count() != 0 && recorder.morph_count() != rig.mesh.morph_channel_count())
    return Error{"live session: the recorder was made for " + std::to_string(recorder.morph_count()) +
                 " morph weights, the character has " + std::to_string(rig.mesh.morph_channel_count())};
  auto live = LivePose::create(rig, plan, options.method);
  if (!live.ok()) return Error{live.error()};
  return std::unique_ptr<LiveSession>(
      new LiveSession(rig, plan, recorder, std::move(options), std::move(live).value()));
}

void LiveSession::rebind_if_changed(const std::vector<PhysicalPart>& parts) {
  if (have_tree_ && same_tree(parts, bound_parts_)) return;
  have_tree_ = true;
  bound_parts_ = parts;
  BindOptions bind;
  bind.accept_free_joints = mapping_ != nullptr || accept_free_joints_;
  binding_ = bind_device(*plan_, parts, bind);
  ++rebinds_;
  std::vector<PartTrack> free(binding_.free_joints.size());
  for (size_t f = 0; f < free.size(); ++f) {
    free[f].clock = SampleClock(clock_options_);
    for (const PartTrack& old : free_tracks_)
      if (old.id == binding_.free_joints[f]) free[f] = old;
    free[f].id = binding_.free_joints[f];
  }
  free_tracks_ = std::move(free);
  free_angles_.resize(free_tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const uint32_t id = binding_.bound && i < binding_.part_ids.size() ? binding_.part_ids[i] : 0;
    if (tracks_[i].id != id) {
      tracks_[i].id = id;
      tracks_[i].heard = false;
      tracks_[i].counted = false;
      tracks_[i].history.clear();
      tracks_[i].clock.reset();
    }
  }
}

namespace {
// The frame's newest DATA of part `id`, null when it has none.
const PartSample* sample_of(const DeviceFrame& frame, uint32_t id) {
  const PartSample* s = nullptr;
  for (const PartSample& c : frame.samples)
    if (c.id == id) s = &c;
  return s;
}
}  // namespace

bool LiveSession::step(const DeviceFrame& frame, const DeviceCalibration& calibration) {
  rebind_if_changed(frame.parts);
  if (!binding_.bound) return false;
  const bool recording = recorder_->recording() && !virtual_take_;
  bool changed = false;
  fresh_.assign(tracks_.size(), 0);
  free_fresh_.assign(free_tracks_.size(), 0);
  for (size_t i = 0; i < tracks_.size(); ++i) {
    PartTrack& t = tracks_[i];
    if (plan_->parts[i].kind != PartKind::kJoint || t.id == 0) continue;
    const PartSample* s = sample_of(frame, t.id);
    if (!s || s->arrival < 0) continue;
    count_link(t, *s);
    for (const EarlierSample& e : s->earlier)  // recovered (or not yet taken) samples, at their own times
      if (t.heard && e.arrival > t.arrival + 1e-9 && e.arrival < s->arrival - 1e-9) {
        take_sample(i, e.arrival, e.sensor_angles, calibration, recording);
        changed = true;
      }
    if (t.heard && s->data_seq == t.seq) continue;  // nothing new from this part: never repeat a value
    t.seq = s->data_seq;
    take_sample(i, s->arrival, s->sensor_angles, calibration, recording);
    changed = true;
  }
  // Free joints: their newest genuine samples (they drive no bone, only the mapping's weights).
  bool free_changed = false;
  for (size_t f = 0; f < free_tracks_.size(); ++f) {
    PartTrack& t = free_tracks_[f];
    const PartSample* s = sample_of(frame, t.id);
    if (!s || s->arrival < 0 || (t.heard && s->data_seq == t.seq)) continue;
    t.heard = true;
    t.seq = s->data_seq;
    t.sample_time = t.clock.on_sample(s->arrival);
    free_angles_[f] = calibrated_angles(calibration, t.id, s->sensor_angles);
    free_fresh_[f] = 1;
    free_changed = true;
  }
  if (mapping_)
    if (const double newest = newest_fresh_source_time(); newest >= 0) update_weights(recording, newest - take_start_);
  const bool filled = recording && record_fill_keys();  // poses the live pose at the keys' times
  if (changed || filled) live_->update_from_angles(angles_, root_placement_);
  if (recording) journal_if_due(frame.time - take_start_);
  return changed || free_changed;
}

void LiveSession::take_sample(size_t i, double arrival, const std::array<double, 4>& sensor_angles,
                              const DeviceCalibration& calibration, bool recording) {
  PartTrack& t = tracks_[i];
  const double previous = t.heard ? t.sample_time : -1.0;
  const double sample_time = t.clock.on_sample(arrival);
  if (previous >= 0) quality_.worst_silence = std::max(quality_.worst_silence, sample_time - previous);
  quality_.samples++;
  t.heard = true;
  t.arrival = arrival;
  t.sample_time = sample_time;
  fresh_[i] = 1;
  angles_[i] = calibrated_angles(calibration, t.id, sensor_angles);
  if (t.history.size() == kHistory) t.history.erase(t.history.begin());
  t.history.push_back({sample_time, angles_[i]});
  if (recording) record_sample(i);
}

double LiveSession::newest_fresh_source_time() const {
  double newest = -1.0;
  for (const MorphSource& src : mapping_->sources) {
    const size_t k = static_cast<size_t>(src.index);
    if (src.kind == MorphSourceKind::kFreeJoint && k < free_fresh_.size() && free_fresh_[k])
      newest = std::max(newest, free_tracks_[k].sample_time);
    if (src.kind == MorphSourceKind::kPlanJoint && k < fresh_.size() && fresh_[k])
      newest = std::max(newest, tracks_[k].sample_time);
  }
  return newest;
}

Status LiveSession::set_morph_mapping(const MorphMapping* mapping) {
  if (mapping)
    if (Status s = check_morph_mapping(*mapping, rig_->mesh.morph_channel_count(), plan_); !s) return s;
  mapping_ = mapping;
  have_tree_ = false;  // rebind: free joints are accepted only with a mapping
  weights_ = default_morph_weights(rig_->mesh.morphs);
  if (mapping_) update_weights(false, 0.0);
  return {};
}

void LiveSession::set_accept_free_joints(bool accept) {
  if (accept == accept_free_joints_) return;
  accept_free_joints_ = accept;
  have_tree_ = false;  // rebind at the next step
}

void LiveSession::update_weights(bool recording, double key_time) {
  source_angles_.assign(mapping_->sources.size(), JointAngles{});
  for (size_t i = 0; i < mapping_->sources.size(); ++i) {
    const MorphSource& src = mapping_->sources[i];
    const size_t k = static_cast<size_t>(src.index);
    switch (src.kind) {
      case MorphSourceKind::kFreeJoint:
        if (k < free_angles_.size()) source_angles_[i] = free_angles_[k];
        break;
      case MorphSourceKind::kPlanJoint:
        if (k < angles_.size()) source_angles_[i] = angles_[k];
        break;
      case MorphSourceKind::kSlider:     // the window's Blend shapes sliders (blend_shape_control.h)
      case MorphSourceKind::kPoseJoint:  // the window's puppet or clip pose: not a live-session source
        break;
    }
  }
  weights_ = default_morph_weights(rig_->mesh.morphs);
  if (Status s = evaluate_morph_mapping(*mapping_, source_angles_, weights_); !s) {
    error_ = s.error();
    return;
  }
  if (!recording || recorder_->morph_count() == 0 || key_time < 0 || key_time <= weights_keyed_to_ + 1e-9) return;
  TakeKey key;
  key.time = key_time;
  key.partial = true;
  key.weights = weights_;
  if (Status s = recorder_->add_key(std::move(key)); !s)
    error_ = s.error();
  else
    weights_keyed_to_ = key_time;
}

void LiveSession::count_link(PartTrack& t, const PartSample& s) {
  // Counts that went backwards: the decoder was reset (a new connection); start again from them.
  const uint64_t sent = s.samples + s.samples_recovered + s.samples_lost;
  if (t.counted && s.messages >= t.messages_seen && s.lost >= t.lost_seen && sent >= t.sent_seen &&
      s.samples_recovered >= t.recovered_seen && s.samples_lost >= t.samples_lost_seen && s.gaps >= t.gaps_seen) {
    quality_.received += s.messages - t.messages_seen;
    quality_.lost += s.lost - t.lost_seen;
    quality_.samples_sent += sent - t.sent_seen;
    quality_.samples_recovered += s.samples_recovered - t.recovered_seen;
    quality_.samples_lost += s.samples_lost - t.samples_lost_seen;
    quality_.device_gaps += s.gaps - t.gaps_seen;
  }
  quality_.longest_device_gap = std::max(quality_.longest_device_gap, s.longest_gap);
  t.counted = true;
  t.messages_seen = s.messages;
  t.lost_seen = s.lost;
  t.sent_seen = sent;
  t.recovered_seen = s.samples_recovered;
  t.samples_lost_seen = s.samples_lost;
  t.gaps_seen = s.gaps;
}

bool LiveSession::step_virtual(double time, std::span<const JointAngles> part_angles) {
  const size_t n = std::min(part_angles.size(), angles_.size());
  std::copy_n(part_angles.begin(), n, angles_.begin());
  live_->update_from_angles(angles_, root_placement_);
  if (mapping_) update_weights(false, 0.0);  // a virtual take keys the weights with its full keys
  if (recorder_->recording() && virtual_take_) {
    const double t = time - take_start_;
    if (last_key_time_ < 0 || t - last_key_time_ >= options_.frame_period - 1e-9) {
      Status s;
      if (recorder_->morph_count() > 0) {
        Pose pose = live_->pose();
        pose.weights = weights_;
        s = recorder_->add_key(t, pose, live_->roots());
      } else {
        s = recorder_->add_key(t, live_->pose(), live_->roots());
      }
      if (!s)
        error_ = s.error();
      else
        last_key_time_ = t;
    }
    journal_if_due(t);
  }
  return true;
}

void LiveSession::record_sample(size_t part) {
  PartTrack& p = tracks_[part];
  const int d = driven_[part];
  const double t = p.sample_time - take_start_;
  if (t < 0 || d < 0) return;  // a sample from before the take started
  if (t - p.keyed_to > options_.gap_seconds) {
    TakeGap gap;
    gap.start = p.keyed_to;
    gap.end = t;
    gap.parts.push_back(plan_->parts[part].label);
    if (Status s = recorder_->add_gap(std::move(gap)); !s) error_ = s.error();
  }
  // The bone's rotation from this sample alone: what LivePose gives a driven bone (the fill never changes
  // it), with the root placement on a root.
  const Retarget& r = live_->retarget();
  const int bone = r.bones[d];
  Eigen::Quaterniond q = r.pre[d] * joint_rotation(angles_[part]) * r.post[d];
  if (is_root_[bone]) q = (root_placement_.rotation * q).normalized();
  TakeKey key;
  key.time = t;
  key.partial = true;
  key.joints = {bone};
  key.rotations = {q};
  if (Status s = recorder_->add_key(std::move(key)); !s) {
    error_ = s.error();
    return;
  }
  p.keyed_to = t;
  last_key_seq_[part] = p.seq;
  ++part_keys_[part];
}

bool LiveSession::angles_at(const PartTrack& p, double time, JointAngles& out) const {
  constexpr double kSame = 1e-9;
  const std::vector<TimedAngles>& h = p.history;
  if (h.empty() || h.front().time > time + kSame || h.back().time < time - kSame) return false;
  size_t b = 0;
  while (h[b].time < time - kSame) ++b;  // the first sample at or after `time` (exists: see above)
  if (b == 0 || std::abs(h[b].time - time) <= kSame) {
    out = h[b].angles;
    return true;
  }
  const TimedAngles& a = h[b - 1];
  if (h[b].time - a.time > options_.gap_seconds) return false;  // the part was silent: nothing to key
  out = lerp_angles(a.angles, h[b].angles, (time - a.time) / (h[b].time - a.time));
  return true;
}

bool LiveSession::record_fill_keys() {
  if (filled_.empty() && live_->roots().empty()) return false;
  // Every part has sampled at or after `reach` (host seconds): the filled bones are known up to it.
  double reach = 0.0;
  bool any = false;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (plan_->parts[i].kind != PartKind::kJoint) continue;
    if (!tracks_[i].heard) return false;
    reach = any ? std::min(reach, tracks_[i].sample_time) : tracks_[i].sample_time;
    any = true;
  }
  if (!any) return false;
  bool made = false;
  const int roots = static_cast<int>(live_->roots().size());
  for (; take_start_ + next_fill_ <= reach + 1e-9; next_fill_ += options_.frame_period) {
    const double at = take_start_ + next_fill_;
    key_angles_ = angles_;
    bool known = true;
    for (size_t i = 0; i < tracks_.size() && known; ++i)
      if (plan_->parts[i].kind == PartKind::kJoint) known = angles_at(tracks_[i], at, key_angles_[i]);
    if (!known) continue;
    live_->update_from_angles(key_angles_, root_placement_);
    made = true;
    TakeKey key;
    key.time = next_fill_;
    key.partial = true;
    key.joints = filled_;
    key.rotations.reserve(filled_.size());
    for (int j : filled_) key.rotations.push_back(live_->pose().local[j].rotation);
    key.root_translations.reserve(roots);
    for (int root : live_->roots()) key.root_translations.push_back(live_->pose().local[root].translation);
    if (Status s = recorder_->add_key(std::move(key)); !s) error_ = s.error();
  }
  return made;
}

void LiveSession::journal_if_due(double take_time) {
  if (take_time - last_flush_ < options_.journal_period - 1e-9) return;
  last_flush_ = take_time;
  if (Status s = flush_journal(); !s) error_ = s.error();
}

Status LiveSession::flush_journal() {
  if (!journal_sink || !recorder_->has_pending_events()) return {};
  return journal_sink(recorder_->drain_events());
}

Result<int> LiveSession::begin_take(const std::string& name, double time, bool virtual_device) {
  if (!virtual_device && !binding_.bound)
    return Error{"the device is not bound to the plan yet: a take cannot start"};
  if (std::none_of(plan_->parts.begin(), plan_->parts.end(),
                   [](const PlanPart& p) { return p.kind == PartKind::kJoint; }) &&
      (virtual_device || binding_.free_joints.empty()))
    return Error{"the plan has no joint parts: there is nothing to record"};
  auto id = recorder_->begin_take(name, TakeMode::kContinuous);
  if (!id.ok()) return id;
  take_start_ = time;
  last_key_time_ = -1.0;
  last_flush_ = 0.0;
  virtual_take_ = virtual_device;
  next_fill_ = 0.0;
  for (PartTrack& t : tracks_) t.keyed_to = 0.0;  // a part's keys use its samples from after the start
  weights_keyed_to_ = -1.0;
  std::fill(part_keys_.begin(), part_keys_.end(), 0);
  std::fill(last_key_seq_.begin(), last_key_seq_.end(), -1);
  return id;
}

Status LiveSession::end_take(double time) {
  if (!recorder_->recording()) return {};
  const double t = time - take_start_;
  if (!virtual_take_) {  // a part silent at the end: a gap from its last key
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (plan_->parts[i].kind != PartKind::kJoint || t - tracks_[i].keyed_to <= options_.gap_seconds) continue;
      TakeGap gap;
      gap.start = tracks_[i].keyed_to;
      gap.end = t;
      gap.parts.push_back(plan_->parts[i].label);
      if (Status s = recorder_->add_gap(std::move(gap)); !s) error_ = s.error();
    }
  }
  recorder_->end_take();
  return flush_journal();
}

}  // namespace tangible
