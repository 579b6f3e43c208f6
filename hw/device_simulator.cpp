#include "hw/device_simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "hw/message.h"

namespace tangible::hw {

struct DeviceSimulator::Sim {
  DeviceSimulator* owner = nullptr;
  int index = 0;
  tg_part_config config{};
  tg_part part{};
  tg_host_board board{};
  int64_t off_until_ms = 0;  // a fault rooted here keeps the subtree off until then
  bool was_powered = false;
  tg_framer own_framer{};  // watches what this part sends up, to record the messages it created
};

DeviceSimulator::DeviceSimulator(DeviceDescription device, Motion motion, FaultSpec faults,
                                 std::vector<JointCalibration> calibration)
    : device_(std::move(device)),
      motion_(std::move(motion)),
      spec_(faults),
      calibration_(std::move(calibration)),
      rng_(faults.seed),
      baud_(faults.link_speed ? device_.link_baud : 0) {
  calibration_.resize(device_.parts.size());
  for (size_t i = 0; i < device_.parts.size(); ++i) {
    const DevicePart& d = device_.parts[i];
    auto s = std::make_unique<Sim>();
    s->owner = this;
    s->index = static_cast<int>(i);
    tg_part_config& c = s->config;
    c.id = d.id;
    c.type.part_kind = d.kind == PartKind::kJoint ? TG_PART_JOINT : TG_PART_SPLITTER;
    c.type.subtype = d.kind == PartKind::kJoint ? TG_SUBTYPE_NONE : static_cast<uint8_t>(d.subtype);
    std::memcpy(c.type.colour, d.colour.data(), 3);
    c.type.fw_major = TG_FW_MAJOR;
    c.type.fw_minor = TG_FW_MINOR;
    c.type.outlets = d.kind == PartKind::kJoint ? 1 : static_cast<uint8_t>(d.outlet_rotations.size());
    for (size_t k = 0; k < d.outlet_rotations.size() && k < TG_MAX_OUTLETS; ++k) {
      const Eigen::Quaterniond& q = d.outlet_rotations[k];
      const double v[4] = {q.w(), q.x(), q.y(), q.z()};
      for (int a = 0; a < 4; ++a) c.outlet_q14[k][a] = static_cast<int16_t>(std::lround(v[a] * TG_Q14_ONE));
    }
    tg_host_board_init(&s->board);
    s->board.on_read = &DeviceSimulator::on_read;
    s->board.tx_room = &DeviceSimulator::tx_room;
    s->board.user = s.get();
    parts_.push_back(std::move(s));
  }
  angles_.assign(device_.parts.size(), JointAngles{});
  wires_.assign(device_.parts.size(), Wire{});
  if (spec_.unplug_every > 0 && device_.parts.size() > 1)
    next_unplug_ms_ =
        static_cast<int64_t>(std::exponential_distribution<double>(1.0 / spec_.unplug_every)(rng_) * 1000) +
        500;
  if (spec_.power_every > 0)
    next_power_ms_ =
        static_cast<int64_t>(std::exponential_distribution<double>(1.0 / spec_.power_every)(rng_) * 1000) +
        500;
}

DeviceSimulator::~DeviceSimulator() = default;

void DeviceSimulator::on_read(void* user, const tg_host_board* b) {
  Sim* s = static_cast<Sim*>(user);
  DeviceSimulator* self = s->owner;
  DataTruth t;
  t.time = self->now();
  t.sensor = uncalibrate(self->angles_[s->index], self->calibration_[s->index]);
  for (int a = 0; a < 4; ++a) t.raw[a] = b->raw_angles[a];
  t.sample = s->part.sample;  // sample number and seq of the DATA being built
  const uint64_t key = (static_cast<uint64_t>(s->config.id) << 16) | s->part.seq;
  self->data_truth_.emplace(key, t);
  self->sample_truth_.emplace((static_cast<uint64_t>(s->config.id) << 16) | s->part.sample, t);
}

size_t DeviceSimulator::tx_room(void* user, const tg_host_board* b, uint8_t port) {
  const Sim* s = static_cast<const Sim*>(user);
  const DeviceSimulator* self = s->owner;
  if (self->baud_ <= 0) return SIZE_MAX;
  const size_t slot = port == TG_PORT_UP ? 0u : port + 1u;
  size_t queued = b->out_len[slot];
  if (port == TG_PORT_UP) {
    queued += self->wires_[s->index].up.size();
  } else {
    for (size_t c = 0; c < self->device_.parts.size(); ++c)
      if (self->device_.parts[c].parent == s->index && self->device_.parts[c].port == port)
        queued += self->wires_[c].down.size();
  }
  const size_t cap = static_cast<size_t>(self->device_.tx_buffer);
  return queued >= cap ? 0 : cap - queued;
}

bool DeviceSimulator::powered(int part) const {
  for (int i = part; i >= 0; i = device_.parts[i].parent)
    if (now_ms_ < parts_[i]->off_until_ms) return false;
  return true;
}

bool DeviceSimulator::connected(int part) const { return powered(part); }

void DeviceSimulator::start_fault(FaultEvent::Kind kind, int part, double seconds) {
  const int64_t until = now_ms_ + std::max<int64_t>(1, std::llround(seconds * 1000));
  parts_[part]->off_until_ms = std::max(parts_[part]->off_until_ms, until);
  fault_log_.push_back({kind, part, now(), until / 1000.0});
}

void DeviceSimulator::unplug(int part, double seconds) { start_fault(FaultEvent::kUnplug, part, seconds); }

void DeviceSimulator::schedule_random_faults() {
  const int n = static_cast<int>(device_.parts.size());
  auto active = [&](FaultEvent::Kind kind) {
    for (const FaultEvent& f : fault_log_)
      if (f.kind == kind && now() < f.end) return true;
    return false;
  };
  if (next_unplug_ms_ >= 0 && now_ms_ >= next_unplug_ms_) {
    if (!active(FaultEvent::kUnplug)) {  // one unplugged subtree at a time
      const int part = std::uniform_int_distribution<int>(1, n - 1)(rng_);
      start_fault(FaultEvent::kUnplug, part,
                  std::uniform_real_distribution<double>(spec_.unplug_min, spec_.unplug_max)(rng_));
    }
    next_unplug_ms_ =
        now_ms_ +
        static_cast<int64_t>(std::exponential_distribution<double>(1.0 / spec_.unplug_every)(rng_) * 1000) +
        1;
  }
  if (next_power_ms_ >= 0 && now_ms_ >= next_power_ms_) {
    if (!active(FaultEvent::kPowerLoss)) {
      const int part = std::uniform_int_distribution<int>(0, n - 1)(rng_);
      start_fault(FaultEvent::kPowerLoss, part,
                  std::uniform_real_distribution<double>(spec_.power_min, spec_.power_max)(rng_));
    }
    next_power_ms_ =
        now_ms_ +
        static_cast<int64_t>(std::exponential_distribution<double>(1.0 / spec_.power_every)(rng_) * 1000) + 1;
  }
}

bool DeviceSimulator::faulty(uint8_t& b, bool apply) {
  if (!apply || (spec_.drop <= 0 && spec_.corrupt <= 0)) return true;
  const double x = std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
  if (x < spec_.drop) {
    stats_.dropped++;
    return false;
  }
  if (x < spec_.drop + spec_.corrupt) {
    b ^= static_cast<uint8_t>(std::uniform_int_distribution<int>(1, 255)(rng_));
    stats_.corrupted++;
  }
  return true;
}

void DeviceSimulator::record_own(int part, const uint8_t* bytes, size_t n) {
  Sim& s = *parts_[part];
  uint8_t m[TG_MSG_MAX];
  for (size_t i = 0; i < n; ++i) {
    const int len = tg_framer_push(&s.own_framer, bytes[i], m);
    if (len <= 0 || tg_check(m, static_cast<size_t>(len)) != TG_OK) continue;
    if (tg_kind_of(m) > TG_KIND_CHILD || tg_creator_of(m) != s.config.id) continue;
    created_.emplace(reinterpret_cast<const char*>(m), static_cast<size_t>(len) - 7u);
  }
}

bool DeviceSimulator::created(const uint8_t* body, size_t n) const {
  return created_.count(std::string(reinterpret_cast<const char*>(body), n)) != 0;
}

std::vector<DataTruth> DeviceSimulator::data_truth(uint32_t id, uint16_t seq) const {
  std::vector<DataTruth> out;
  auto [a, b] = data_truth_.equal_range((static_cast<uint64_t>(id) << 16) | seq);
  for (auto it = a; it != b; ++it) out.push_back(it->second);
  return out;
}

std::vector<DataTruth> DeviceSimulator::sample_truth(uint32_t id, uint16_t sample) const {
  std::vector<DataTruth> out;
  auto [a, b] = sample_truth_.equal_range((static_cast<uint64_t>(id) << 16) | sample);
  for (auto it = a; it != b; ++it) out.push_back(it->second);
  return out;
}

const tg_part_stats& DeviceSimulator::part_stats(int part) const { return parts_.at(part)->part.stats; }

const tg_queue& DeviceSimulator::part_queue(int part) const { return parts_.at(part)->part.queue; }

void DeviceSimulator::host_write(const uint8_t* bytes, size_t n) {
  from_host_.insert(from_host_.end(), bytes, bytes + n);
  stats_.bytes_from_host += n;
}

std::vector<uint8_t> DeviceSimulator::host_read() {
  std::vector<uint8_t> out;
  out.swap(to_host_);
  stats_.bytes_to_host += out.size();
  return out;
}

void DeviceSimulator::queue(std::deque<uint8_t>& q, const uint8_t* bytes, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (baud_ > 0 && q.size() >= static_cast<size_t>(device_.tx_buffer)) {
      stats_.overflowed++;
      continue;
    }
    q.push_back(bytes[i]);
  }
  stats_.max_backlog = std::max(stats_.max_backlog, q.size());
}

bool DeviceSimulator::carry(int i, const std::vector<bool>& on, uint32_t ms) {
  Wire& w = wires_[i];
  const bool limited = baud_ > 0;
  const int parent = device_.parts[i].parent;
  bool moved = false;
  // Downward first (a poll is short), then upward; one byte costs one unit of the wire's credit.
  while (!w.down.empty() && (!limited || w.credit >= 1.0)) {
    uint8_t b = w.down.front();
    w.down.pop_front();
    w.credit -= 1.0;
    moved = true;
    if (parent < 0) stats_.host_wire_bytes++;
    if (faulty(b, parent < 0 || spec_.all_links) && on[i]) tg_part_rx(&parts_[i]->part, TG_PORT_UP, b, ms);
  }
  while (!w.up.empty() && (!limited || w.credit >= 1.0)) {
    uint8_t b = w.up.front();
    w.up.pop_front();
    w.credit -= 1.0;
    moved = true;
    if (parent < 0) {
      stats_.host_wire_bytes++;
      if (faulty(b, true)) to_host_.push_back(b);
    } else if (on[parent] && faulty(b, spec_.all_links)) {
      tg_part_rx(&parts_[parent]->part, static_cast<uint8_t>(device_.parts[i].port), b, ms);
    }
  }
  return moved;
}

void DeviceSimulator::advance_to(double t) {
  const int64_t target = static_cast<int64_t>(std::floor(t * 1000.0 + 1e-6));
  while (now_ms_ < target) {
    ++now_ms_;
    step();
  }
}

void DeviceSimulator::step() {
  const uint32_t ms = static_cast<uint32_t>(now_ms_);
  const int n = static_cast<int>(parts_.size());
  schedule_random_faults();
  std::vector<bool> on(n);
  for (int i = 0; i < n; ++i) {
    on[i] = powered(i);
    Sim& s = *parts_[i];
    if (on[i] && !s.was_powered) {  // (re)boot: empty queues, sequence 0
      tg_part_init(&s.part, &s.config, &tg_host_board_ops, &s.board, ms);
      tg_host_board_init(&s.board);
      s.board.on_read = &DeviceSimulator::on_read;
      s.board.tx_room = &DeviceSimulator::tx_room;
      s.board.user = &s;
      tg_framer_reset(&s.own_framer);
    }
    s.was_powered = on[i];
  }
  motion_.evaluate(now(), angles_);
  for (int i = 0; i < n; ++i) {
    if (!on[i] || device_.parts[i].kind != PartKind::kJoint) continue;
    const auto sensor = uncalibrate(angles_[i], calibration_[i]);
    for (int a = 0; a < 4; ++a) parts_[i]->board.raw_angles[a] = radians_to_raw(sensor[a]);
  }
  // The wires' speed: each may carry baud / 10 bytes a second (a millisecond's worth, no bursts beyond).
  // A wire with a powered-off end loses what waits on it.
  const double per_ms = baud_ / 10000.0;
  for (int i = 0; i < n; ++i) {
    Wire& w = wires_[i];
    const int parent = device_.parts[i].parent;
    if (!on[i] || (parent >= 0 && !on[parent])) {
      w.up.clear();
      w.down.clear();
    }
    w.credit = std::min(w.credit + per_ms, std::max(per_ms, 1.0));
  }
  // The host's bytes wait for the base part's wire (they reach the base if it is plugged in and powered).
  if (!from_host_.empty()) {
    if (n > 0) queue(wires_[0].down, from_host_.data(), from_host_.size());
    from_host_.clear();
  }
  for (int i = 0; i < n; ++i)
    if (on[i]) tg_part_tick(&parts_[i]->part, ms);
  // Move bytes along the wires until nothing moves (answers to polls travel within the same ms when the
  // wires have room).
  uint8_t buf[TG_HOST_OUT_CAP];
  bool host_wire_used = false;
  for (int round = 0; round < 16; ++round) {
    bool moved = false;
    for (int i = 0; i < n; ++i) {
      Sim& s = *parts_[i];
      if (!on[i]) continue;
      if (size_t k = tg_host_board_take(&s.board, TG_PORT_UP, buf, sizeof buf)) {
        moved = true;
        record_own(i, buf, k);
        queue(wires_[i].up, buf, k);
      }
      for (uint8_t port = 0; port < s.config.type.outlets; ++port) {
        const size_t k = tg_host_board_take(&s.board, port, buf, sizeof buf);
        if (k == 0) continue;
        moved = true;
        for (int c = 0; c < n; ++c)
          if (device_.parts[c].parent == i && device_.parts[c].port == port && on[c]) queue(wires_[c].down, buf, k);
      }
    }
    for (int i = 0; i < n; ++i) {
      const bool used = carry(i, on, ms);
      moved = moved || used;
      if (i == 0) host_wire_used = host_wire_used || used;
    }
    if (!moved) break;
  }
  if (n > 0 && !host_wire_used) stats_.host_wire_idle_ms++;
}

}  // namespace tangible::hw
