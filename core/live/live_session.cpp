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
  PartTrack track;
  track.clock = SampleClock(clock);
  tracks_.assign(plan.parts.size(), track);
  last_key_seq_.assign(plan.parts.size(), -1);
}

Result<std::unique_ptr<LiveSession>> LiveSession::create(const Rig& rig, const Plan& plan, Recorder& recorder,
                                                         LiveSessionOptions options) {
  if (recorder.joint_count() != rig.skeleton.joint_count() ||
      recorder.root_count() != static_cast<int>(rig.skeleton.roots().size()))
    return Error{"live session: the recorder was made for another skeleton"};
  auto live = LivePose::create(rig, plan, options.method);
  if (!live.ok()) return Error{live.error()};
  return std::unique_ptr<LiveSession>(
      new LiveSession(rig, plan, recorder, std::move(options), std::move(live).value()));
}

void LiveSession::rebind_if_changed(const std::vector<PhysicalPart>& parts) {
  if (have_tree_ && same_tree(parts, bound_parts_)) return;
  have_tree_ = true;
  bound_parts_ = parts;
  binding_ = bind_device(*plan_, parts);
  ++rebinds_;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const uint32_t id = binding_.bound && i < binding_.part_ids.size() ? binding_.part_ids[i] : 0;
    if (tracks_[i].id != id) {
      tracks_[i].id = id;
      tracks_[i].heard = false;
      tracks_[i].fresh = false;
      tracks_[i].clock.reset();
    }
  }
}

bool LiveSession::step(const DeviceFrame& frame, const DeviceCalibration& calibration) {
  rebind_if_changed(frame.parts);
  if (!binding_.bound) return false;
  bool changed = false;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    PartTrack& t = tracks_[i];
    if (plan_->parts[i].kind != PartKind::kJoint || t.id == 0) continue;
    const PartSample* s = nullptr;
    for (const PartSample& c : frame.samples)
      if (c.id == t.id) s = &c;
    if (!s || s->arrival < 0) continue;
    if (t.heard && s->data_seq == t.seq) continue;  // nothing new from this part: never repeat a value
    const double previous = t.heard ? t.sample_time : -1.0;
    const double sample_time = t.clock.on_sample(s->arrival);
    if (previous >= 0) {
      const double silence = sample_time - previous;
      quality_.worst_silence = std::max(quality_.worst_silence, silence);
      quality_.missed +=
          static_cast<uint64_t>(std::max(0.0, std::round(silence / options_.frame_period) - 1.0));
    }
    quality_.samples++;
    t.previous_time = t.heard ? t.sample_time : -1.0;
    t.previous = angles_[i];
    t.heard = true;
    t.seq = s->data_seq;
    t.sample_time = sample_time;
    if (!t.fresh) t.fresh_time = sample_time;
    t.fresh = true;
    angles_[i] = calibrated_angles(calibration, t.id, s->sensor_angles);
    changed = true;
  }
  if (changed) live_->update_from_angles(angles_, root_placement_);
  if (!recorder_->recording() || virtual_take_) return changed;
  // A key when every bound joint part has a sample not used by a key yet, at the earliest of their newest
  // sample times (the parts sample unsynchronised, within about one frame period of each other).
  double earliest = 0.0;
  int joints = 0;
  bool complete = true;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (plan_->parts[i].kind != PartKind::kJoint) continue;
    complete = complete && tracks_[i].fresh;
    earliest = joints == 0 ? tracks_[i].sample_time : std::min(earliest, tracks_[i].sample_time);
    ++joints;
  }
  if (complete && joints > 0) record_key(earliest);
  journal_if_due(frame.time - take_start_);
  return changed;
}

bool LiveSession::step_virtual(double time, std::span<const JointAngles> part_angles) {
  const size_t n = std::min(part_angles.size(), angles_.size());
  std::copy_n(part_angles.begin(), n, angles_.begin());
  live_->update_from_angles(angles_, root_placement_);
  if (recorder_->recording() && virtual_take_) {
    const double t = time - take_start_;
    if (last_key_time_ < 0 || t - last_key_time_ >= options_.frame_period - 1e-9) {
      if (Status s = recorder_->add_key(t, live_->pose(), live_->roots()); !s)
        error_ = s.error();
      else
        last_key_time_ = t;
    }
    journal_if_due(t);
  }
  return true;
}

void LiveSession::record_key(double sample_time) {
  const double t = sample_time - take_start_;
  if (t < 0) {  // samples from before the take started
    for (PartTrack& p : tracks_) p.fresh = false;
    return;
  }
  if (last_key_time_ >= 0 && t - last_key_time_ > options_.gap_seconds) {
    TakeGap gap;
    gap.start = last_key_time_;
    gap.end = t;
    // The silent parts: their first sample after the previous key came late. When no single part was
    // silent that long (each missed a different frame), the latest one is named.
    int latest = -1;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (plan_->parts[i].kind != PartKind::kJoint) continue;
      const double waited = tracks_[i].fresh_time - take_start_ - last_key_time_;
      if (waited > options_.gap_seconds - 0.5 * options_.frame_period)
        gap.parts.push_back(plan_->parts[i].label);
      if (latest < 0 || tracks_[i].fresh_time > tracks_[latest].fresh_time) latest = static_cast<int>(i);
    }
    if (gap.parts.empty() && latest >= 0) gap.parts.push_back(plan_->parts[latest].label);
    if (Status s = recorder_->add_gap(std::move(gap)); !s) error_ = s.error();
  }
  // The pose at sample_time: a part whose newest sample is later is interpolated between its previous and
  // newest genuine samples (never extrapolated, never a repeated value); the live view keeps the newest.
  key_angles_ = angles_;
  bool aligned = false;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const PartTrack& p = tracks_[i];
    if (plan_->parts[i].kind != PartKind::kJoint || p.sample_time <= sample_time + 1e-9) continue;
    if (p.previous_time < 0 || p.previous_time > sample_time) continue;
    const double s = (sample_time - p.previous_time) / (p.sample_time - p.previous_time);
    const JointAngles& a = p.previous;
    const JointAngles& b = angles_[i];
    key_angles_[i] = {wrap_angle(a.twist1 + s * wrap_angle(b.twist1 - a.twist1)),
                      wrap_angle(a.bend_a + s * wrap_angle(b.bend_a - a.bend_a)),
                      wrap_angle(a.bend_b + s * wrap_angle(b.bend_b - a.bend_b)),
                      wrap_angle(a.twist2 + s * wrap_angle(b.twist2 - a.twist2))};
    aligned = true;
  }
  if (aligned) live_->update_from_angles(key_angles_, root_placement_);
  const Status added = recorder_->add_key(t, live_->pose(), live_->roots());
  if (aligned) live_->update_from_angles(angles_, root_placement_);
  if (!added) {
    error_ = added.error();
    return;
  }
  last_key_time_ = t;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (plan_->parts[i].kind != PartKind::kJoint) continue;
    tracks_[i].fresh = false;
    last_key_seq_[i] = tracks_[i].seq;
  }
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
                   [](const PlanPart& p) { return p.kind == PartKind::kJoint; }))
    return Error{"the plan has no joint parts: there is nothing to record"};
  auto id = recorder_->begin_take(name, TakeMode::kContinuous);
  if (!id.ok()) return id;
  take_start_ = time;
  last_key_time_ = -1.0;
  last_flush_ = 0.0;
  virtual_take_ = virtual_device;
  for (PartTrack& t : tracks_) t.fresh = false;  // the first key uses samples from after the start
  return id;
}

Status LiveSession::end_take(double time) {
  if (!recorder_->recording()) return {};
  const double t = time - take_start_;
  if (!virtual_take_ && last_key_time_ >= 0 && t - last_key_time_ > options_.gap_seconds) {
    TakeGap gap;
    gap.start = last_key_time_;
    gap.end = t;
    for (size_t i = 0; i < tracks_.size(); ++i)
      if (plan_->parts[i].kind == PartKind::kJoint &&
          (!tracks_[i].heard || time - tracks_[i].sample_time > options_.gap_seconds))
        gap.parts.push_back(plan_->parts[i].label);
    if (Status s = recorder_->add_gap(std::move(gap)); !s) error_ = s.error();
  }
  recorder_->end_take();
  return flush_journal();
}

}  // namespace tangible
