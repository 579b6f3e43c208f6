#include "hw/topology.h"

#include <functional>
#include <set>

namespace tangible::hw {

const char* to_string(TopologyEventKind kind) {
  switch (kind) {
    case TopologyEventKind::kAttached:
      return "attached";
    case TopologyEventKind::kDetached:
      return "detached";
    case TopologyEventKind::kTypeChanged:
      return "type changed";
    case TopologyEventKind::kMoved:
      return "moved";
  }
  return "?";
}

void TopologyTracker::heard(uint32_t id, double now, std::vector<TopologyEvent>& events) {
  TrackedPart& p = parts_[id];
  p.id = id;
  p.last_heard = now;
  if (!p.attached) {
    p.attached = true;
    p.attached_since = now;
    TopologyEvent e;
    e.kind = TopologyEventKind::kAttached;
    e.id = id;
    e.time = now;
    e.replug = p.attach_count > 0;
    e.parent = p.parent;
    e.port = p.port;
    events.push_back(e);
    p.attach_count++;
  }
}

void TopologyTracker::observe(const Message& m, double now, std::vector<TopologyEvent>& events) {
  if (m.parent != kHostId) heard(m.parent, now, events);
  heard(m.creator, now, events);
  TrackedPart& p = parts_[m.creator];
  if (!p.placed || p.parent != m.parent || p.port != m.port) {
    const bool moved = p.placed;
    p.parent = m.parent;
    p.port = m.port;
    p.placed = true;
    if (!events.empty() && events.back().id == m.creator &&
        events.back().kind == TopologyEventKind::kAttached && events.back().time == now) {
      events.back().parent = m.parent;  // the attach event just emitted carries the placement
      events.back().port = m.port;
    } else if (moved) {
      events.push_back({TopologyEventKind::kMoved, m.creator, now, p.last_heard, false, m.parent, m.port});
    }
  }
  if (m.kind == MessageKind::kType) {
    if (p.type_known && !(p.type == m.type))
      events.push_back(
          {TopologyEventKind::kTypeChanged, m.creator, now, p.last_heard, false, p.parent, p.port});
    p.type = m.type;
    p.type_known = true;
  }
}

void TopologyTracker::detach_subtree(uint32_t id, double now, std::vector<TopologyEvent>& events) {
  TrackedPart& p = parts_[id];
  if (!p.attached) return;
  p.attached = false;
  events.push_back({TopologyEventKind::kDetached, id, now, p.last_heard, false, p.parent, p.port});
  for (auto& [cid, c] : parts_)
    if (c.attached && c.parent == id) detach_subtree(cid, now, events);
}

void TopologyTracker::tick(double now, std::vector<TopologyEvent>& events) {
  // Parents before children: a timed-out part takes its subtree with it.
  for (const TrackedPart* p : attached_tree())
    if (now - p->last_heard >= kDetachSeconds) detach_subtree(p->id, now, events);
}

std::vector<const TrackedPart*> TopologyTracker::attached_tree() const {
  std::vector<const TrackedPart*> out;
  std::set<uint32_t> listed;
  std::function<void(uint32_t)> visit = [&](uint32_t parent) {
    for (const auto& [id, p] : parts_)
      if (p.attached && p.parent == parent && listed.insert(id).second) {
        out.push_back(&p);
        visit(id);
      }
  };
  visit(kHostId);
  // Attached parts whose parent is not attached (a relay not heard yet) come last, as roots.
  for (const auto& [id, p] : parts_)
    if (p.attached && listed.insert(id).second) {
      out.push_back(&p);
      visit(id);
    }
  return out;
}

}  // namespace tangible::hw
