// TopologyTracker: the tree of parts rebuilt from the parent ids and ports that relays write into
// messages. A part unheard for kDetachSeconds detaches with its subtree; a part heard again after a
// detach is re-attached (re-plug recognised: same id, its history kept). Events feed the UI.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "hw/message.h"

namespace tangible::hw {

constexpr double kDetachSeconds = 2.0;
constexpr uint32_t kHostId = 0;  // parent id of the part plugged into the host

struct TrackedPart {
  uint32_t id = 0;
  bool attached = false;
  bool type_known = false;
  TypeInfo type;
  uint32_t parent = kHostId;
  uint8_t port = TG_PORT_EMPTY;
  bool placed = false;       // parent/port known from a message of its own (not only heard as a relay)
  double last_heard = -1.0;  // newest message created or first-relayed by this part, host seconds
  double attached_since = -1.0;
  int attach_count = 0;  // > 1: re-plugged
};

enum class TopologyEventKind { kAttached, kDetached, kTypeChanged, kMoved };

struct TopologyEvent {
  TopologyEventKind kind = TopologyEventKind::kAttached;
  uint32_t id = 0;
  double time = 0.0;        // host seconds
  double last_heard = 0.0;  // kDetached: when the part was last heard
  bool replug = false;      // kAttached: the id was attached before
  uint32_t parent = 0;      // kAttached, kMoved: new parent and port
  uint8_t port = TG_PORT_EMPTY;
};

const char* to_string(TopologyEventKind kind);

class TopologyTracker {
 public:
  // Takes one accepted message at host time `now`: the creator is alive, and so is its parent (the relay
  // that filled the link section). Appends events to `events`.
  void observe(const Message& m, double now, std::vector<TopologyEvent>& events);
  // Detaches the parts unheard for kDetachSeconds (with their subtrees). Call often (e.g. every poll).
  void tick(double now, std::vector<TopologyEvent>& events);
  void reset() { parts_.clear(); }

  // All parts ever heard, by id (attached or not).
  const std::map<uint32_t, TrackedPart>& parts() const { return parts_; }
  // Attached parts only, parents before children.
  std::vector<const TrackedPart*> attached_tree() const;

 private:
  void heard(uint32_t id, double now, std::vector<TopologyEvent>& events);
  void detach_subtree(uint32_t id, double now, std::vector<TopologyEvent>& events);

  std::map<uint32_t, TrackedPart> parts_;
};

}  // namespace tangible::hw
