// DeviceSimulator: a device built from host-board firmware instances (the parts' own C code), wired as
// a DeviceDescription prescribes, moved by a Motion and disturbed by a FaultSpec. Runs on a simulated
// millisecond clock (advance_to), so it can run faster than real time and deterministically (seeded).
// With FaultSpec::link_speed (--faults ...,speed=kit) links have the device's speed
// (DeviceDescription::link_baud, 10 bits a byte): each half-duplex wire
// carries at most baud / 10 bytes a second in both directions together; what a part sends beyond that
// waits in its transmit buffer and is lost when the buffer is full, as on a real UART chain.
// The host side talks to it through bytes: host_write (what the host sends to the base part) and
// host_read (what the base part sends back). Exposed on a pty by the simulate command or in-process by
// SimulatedPort.
//
// Ground truth for tests: which parts are connected, every fault, every message a part created and the
// exact angles of every DATA message.
#pragma once

#include <array>
#include <deque>
#include <cstdint>
#include <memory>
#include <random>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/device/joint_angles.h"
#include "firmware/board/host/tg_host_board.h"
#include "firmware/part/tg_part.h"
#include "hw/device_description.h"
#include "hw/fault_spec.h"
#include "hw/motion.h"

namespace tangible::hw {

struct FaultEvent {
  enum Kind { kUnplug, kPowerLoss } kind = kUnplug;
  int part = -1;       // subtree root, index into DeviceDescription::parts
  double start = 0.0;  // simulated seconds
  double end = 0.0;
};

struct LinkStats {
  uint64_t bytes_to_host = 0, bytes_from_host = 0;
  uint64_t corrupted = 0, dropped = 0;  // by the byte faults, on all links they apply to
  // The link speed (FaultSpec::link_speed and DeviceDescription::link_baud > 0): bytes a sender's full transmit buffer refused
  // (DeviceDescription::tx_buffer; a real UART chain loses them: the rest of that frame), on every link, and the
  // largest backlog a sender had waiting for its wire, bytes.
  uint64_t overflowed = 0;
  size_t max_backlog = 0;
  // Bytes the host's wire (base part <-> host) carried both ways, and the milliseconds it had none to
  // carry (idle); carried / (elapsed seconds * baud / 10) is its load.
  uint64_t host_wire_bytes = 0;
  uint64_t host_wire_idle_ms = 0;
};

// What a DATA message carried, for checking the host's decoded angles.
struct DataTruth {
  double time = 0.0;               // simulated seconds the sensors were read
  std::array<double, 4> sensor{};  // sensor angles, radians (after uncalibrate)
  std::array<uint16_t, 4> raw{};   // what went on the wire
  uint16_t sample = 0;             // the part's sample number (version-2 DATA)
};

class DeviceSimulator {
 public:
  // calibration: per device part (empty = identity for all).
  DeviceSimulator(DeviceDescription device, Motion motion, FaultSpec faults,
                  std::vector<JointCalibration> calibration = {});
  ~DeviceSimulator();
  DeviceSimulator(const DeviceSimulator&) = delete;
  DeviceSimulator& operator=(const DeviceSimulator&) = delete;

  // Bytes from the host to the base part's inlet; delivered (through host-link faults) at the next ms.
  void host_write(const uint8_t* bytes, size_t n);
  // Bytes the base part sent towards the host since the last call (after host-link faults).
  std::vector<uint8_t> host_read();
  // Runs the device up to simulated time t (seconds), one millisecond at a time.
  void advance_to(double t);
  double now() const { return now_ms_ / 1000.0; }

  // A fault on demand (besides the random ones of the FaultSpec): the subtree of `part` is unplugged for
  // `seconds` from now.
  void unplug(int part, double seconds);

  // --- ground truth ---
  const DeviceDescription& device() const { return device_; }
  // The part is powered and plugged all the way up to the host.
  bool connected(int part) const;
  const std::vector<FaultEvent>& faults() const { return fault_log_; }
  const std::vector<JointAngles>& angles() const { return angles_; }  // model angles now, by part
  const LinkStats& link_stats() const { return stats_; }
  // Whether a part created a message whose first n bytes (header, payload, end-to-end CRC) are `body`.
  bool created(const uint8_t* body, size_t n) const;
  // DATA messages of part `id` with sequence number `seq` (one per boot that reached it).
  std::vector<DataTruth> data_truth(uint32_t id, uint16_t seq) const;
  // The same by sample number (what a recovered sample is known by: Message::sample).
  std::vector<DataTruth> sample_truth(uint32_t id, uint16_t sample) const;
  // Firmware statistics of a part (relay rejects, poll timeouts, ...).
  const tg_part_stats& part_stats(int part) const;
  // Its queue (superseded and dropped messages: tg_queue.h).
  const tg_queue& part_queue(int part) const;

 private:
  struct Sim;
  // The wire between a part and its parent (the host for the base part): bytes waiting in each
  // direction's transmit buffer, and the bytes it may still carry this millisecond.
  struct Wire {
    std::deque<uint8_t> up, down;
    double credit = 0.0;
  };
  static void on_read(void* user, const tg_host_board* b);
  static size_t tx_room(void* user, const tg_host_board* b, uint8_t port);
  void step();  // one millisecond
  void schedule_random_faults();
  void start_fault(FaultEvent::Kind kind, int part, double seconds);
  bool powered(int part) const;
  // The byte faults on one byte (when `apply`): false when it is lost, else b (possibly changed).
  bool faulty(uint8_t& b, bool apply);
  void record_own(int part, const uint8_t* bytes, size_t n);
  void queue(std::deque<uint8_t>& q, const uint8_t* bytes, size_t n);
  // Carries what wire i may this millisecond; returns whether a byte moved.
  bool carry(int i, const std::vector<bool>& on, uint32_t ms);

  DeviceDescription device_;
  Motion motion_;
  FaultSpec spec_;
  std::vector<JointCalibration> calibration_;
  std::vector<std::unique_ptr<Sim>> parts_;
  std::vector<Wire> wires_;  // by part: its inlet's wire
  std::vector<JointAngles> angles_;
  std::vector<uint8_t> from_host_, to_host_;
  int64_t now_ms_ = 0;
  std::mt19937_64 rng_;
  std::vector<FaultEvent> fault_log_;
  int64_t next_unplug_ms_ = -1, next_power_ms_ = -1;
  LinkStats stats_;
  int baud_ = 0;  // the links' speed modelled, bits per second; 0: none (any load arrives at once)
  std::unordered_set<std::string> created_;
  std::unordered_multimap<uint64_t, DataTruth> data_truth_, sample_truth_;
};

}  // namespace tangible::hw
