#include "hw/host_link.h"

#include <algorithm>

namespace tangible::hw {

std::vector<uint8_t> HostLink::poll_frame(uint8_t budget) {
  uint8_t f[TG_POLL_SIZE];
  std::vector<uint8_t> out(TG_FRAME_MAX);
  out.resize(tg_cobs_encode(f, tg_build_poll(f, budget), out.data()));
  return out;
}

const std::vector<Message>& HostLink::feed(const uint8_t* bytes, size_t n, double now) {
  batch_.clear();
  decoder_.feed(bytes, n, now, batch_);
  for (const Message& m : batch_) {
    topology_.observe(m, now, events_);
    Live& l = live_[m.creator];
    if (m.recovered) {  // a sample only: its carrier follows (and is counted, and is the newest)
      SampleRecord r{m.time, m.seq, m.sample, true, {}};
      for (int i = 0; i < 4; ++i) r.angles[i] = raw_to_radians(m.raw_angles[i]);
      l.samples.push_back(r);
      if (l.samples.size() > kRecentSamples) l.samples.pop_front();
      continue;
    }
    const int k = static_cast<int>(m.kind) - 1;
    l.recent[k].push_back(now);
    if (m.kind == MessageKind::kData) {
      // Two samples of a part in one read (an answer holds the two newest DATA of a creator): the older
      // is put at its own time, this one's minus the age it carries, as a recovered sample is; the
      // consumers tell samples apart by their times.
      if (!l.samples.empty() && l.samples.back().time >= now && m.prev_age_ms > 0 &&
          l.samples.back().sample == static_cast<uint16_t>(m.sample - 1u) && m.version != TG_PROTOCOL_VERSION_V1) {
        const double before = l.samples.size() > 1 ? l.samples[l.samples.size() - 2].time + 1e-6 : -1e300;
        l.samples.back().time = std::max(now - m.prev_age_ms / 1000.0, before);
      }
      SampleRecord r{now, m.seq, m.sample, false, {}};
      for (int i = 0; i < 4; ++i) r.angles[i] = raw_to_radians(m.raw_angles[i]);
      l.samples.push_back(r);
      if (l.samples.size() > kRecentSamples) l.samples.pop_front();
      l.has_angles = true;
      l.raw = m.raw_angles;
      l.data_seq = m.seq;
      l.data_time = now;
    } else if (m.kind == MessageKind::kChild) {
      if (l.outlets.size() <= m.outlet) l.outlets.resize(m.outlet + 1u, {0, 0, 0, 0});
      for (int i = 0; i < 4; ++i) l.outlets[m.outlet][i] = m.outlet_q14[i] / static_cast<double>(TG_Q14_ONE);
    }
  }
  for (auto& [id, l] : live_)
    for (auto& q : l.recent)
      while (!q.empty() && q.front() < now - 1.0) q.pop_front();
  return batch_;
}

void HostLink::tick(double now) { topology_.tick(now, events_); }

std::vector<TopologyEvent> HostLink::take_events() {
  std::vector<TopologyEvent> out;
  out.swap(events_);
  return out;
}

void HostLink::reset() {
  decoder_.reset();
  topology_.reset();
  live_.clear();
  batch_.clear();
  events_.clear();
}

DeviceState HostLink::snapshot(double now) const {
  DeviceState s;
  s.version = ++version_;
  s.time = now;
  s.totals = decoder_.totals();
  auto add = [&](const TrackedPart& t) {
    PartState p;
    p.id = t.id;
    p.attached = t.attached;
    p.type_known = t.type_known;
    p.type = t.type;
    p.parent = t.parent;
    p.port = t.port;
    p.attach_count = t.attach_count;
    p.last_heard = t.last_heard;
    if (auto it = decoder_.parts().find(t.id); it != decoder_.parts().end()) p.counters = it->second;
    if (auto it = live_.find(t.id); it != live_.end()) {
      const Live& l = it->second;
      p.has_angles = l.has_angles;
      p.raw_angles = l.raw;
      for (int i = 0; i < 4; ++i) p.angles[i] = raw_to_radians(l.raw[i]);
      p.data_seq = l.data_seq;
      p.data_time = l.data_time;
      p.outlet_rotations = l.outlets;
      p.recent_samples.assign(l.samples.begin(), l.samples.end());
      double* rates[3] = {&p.data_rate, &p.type_rate, &p.child_rate};
      for (int k = 0; k < 3; ++k)
        *rates[k] = static_cast<double>(
            std::count_if(l.recent[k].begin(), l.recent[k].end(), [&](double t0) { return t0 > now - 1.0; }));
    }
    s.parts.push_back(std::move(p));
  };
  for (const TrackedPart* t : topology_.attached_tree()) add(*t);
  for (const auto& [id, t] : topology_.parts())
    if (!t.attached) add(t);
  return s;
}

}  // namespace tangible::hw
