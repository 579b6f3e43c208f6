#include "app/model/key_edits.h"

#include <cstdio>

namespace tangible::app {

namespace {

// The take's keys become `keys` (delete all, insert each). False when the take no longer exists.
bool restore_take_keys(Recorder& rec, int take_id, const std::vector<TakeKey>& keys) {
  const Take* t = rec.find_take(take_id);
  if (!t) return false;
  bool ok = true;
  for (int k = static_cast<int>(t->keys.size()) - 1; k >= 0; --k) ok = rec.delete_key(take_id, k).ok() && ok;
  for (const TakeKey& key : keys) ok = rec.insert_key(take_id, key).ok() && ok;
  return ok;
}

// The edited take, made on first use.
Result<int> keyframe_take(Document& doc) {
  Recorder& rec = doc.takes.recorder();
  if (const Take* t = rec.find_take(doc.keys.take_id); t && t->mode == TakeMode::kKeyframe) return t->id;
  if (rec.recording()) return Error{"a take is being recorded (Live tab): stop it first"};
  auto id = rec.begin_take("pose", TakeMode::kKeyframe);
  if (!id) return Error{id.error()};
  rec.end_take();
  doc.keys.take_id = *id;
  return *id;
}

// Runs `change` on the edited take's keys as one undo step.
template <class Change>
ActionResult key_step(Document& doc, bool create, Change change) {
  Result<int> id = create ? keyframe_take(doc) : Result<int>(doc.keys.take_id);
  if (!id) return Error{id.error()};
  Recorder& rec = doc.takes.recorder();
  const Take* t = rec.find_take(*id);
  if (!t) return Error{"no keys to edit: set a key first"};
  std::vector<TakeKey> before = t->keys;
  ActionResult r = change(rec, *id);
  if (!r) {
    restore_take_keys(rec, *id, before);
    return r;
  }
  std::vector<TakeKey> after = rec.find_take(*id)->keys;
  const int take_id = *id;
  doc.undo.push({EditKind::kKeys,
                 [&rec, &doc, take_id, before] {
                   doc.keys.selected_key = -1;
                   return restore_take_keys(rec, take_id, before);
                 },
                 [&rec, &doc, take_id, after] {
                   doc.keys.selected_key = -1;
                   return restore_take_keys(rec, take_id, after);
                 }});
  if (Status s = doc.takes.flush(); !s) r->warnings.push_back(s.error());
  return r;
}

std::string seconds_text(const char* what, double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s %.2f s", what, t);
  return buf;
}

}  // namespace

const Take* edited_take(const Document& doc) {
  const Take* t = doc.takes.recorder().find_take(doc.keys.take_id);
  return t && t->mode == TakeMode::kKeyframe ? t : nullptr;
}

ActionResult set_key_at_cursor(Document& doc, TakeKey key) {
  key.time = doc.keys.time;
  ActionResult r = key_step(doc, true, [&key](Recorder& rec, int id) -> ActionResult {
    if (Status s = rec.insert_key(id, std::move(key)); !s) return Error{s.error()};
    return Report{};
  });
  if (!r) return r;
  r->message = seconds_text("key at", doc.keys.time);
  doc.keys.time += doc.keys.key_step;
  return r;
}

ActionResult delete_key(Document& doc, int index) {
  ActionResult r = key_step(doc, false, [index](Recorder& rec, int id) -> ActionResult {
    if (Status s = rec.delete_key(id, index); !s) return Error{s.error()};
    return Report{"deleted key " + std::to_string(index + 1), {}};
  });
  if (r) doc.keys.selected_key = -1;
  return r;
}

ActionResult move_key(Document& doc, int index, double to_seconds) {
  ActionResult r = key_step(doc, false, [index, to_seconds](Recorder& rec, int id) -> ActionResult {
    const Take* t = rec.find_take(id);
    if (index < 0 || index >= static_cast<int>(t->keys.size()))
      return Error{"take '" + t->name + "': no key " + std::to_string(index + 1)};
    TakeKey k = t->keys[index];
    if (Status s = rec.delete_key(id, index); !s) return Error{s.error()};
    k.time = to_seconds;
    if (Status s = rec.insert_key(id, std::move(k)); !s) return Error{s.error()};
    return Report{seconds_text("moved the key to", to_seconds), {}};
  });
  if (r) doc.keys.selected_key = -1;
  return r;
}

ActionResult copy_key_to_cursor(Document& doc, int index) {
  const double to = doc.keys.time;
  return key_step(doc, false, [index, to](Recorder& rec, int id) -> ActionResult {
    const Take* t = rec.find_take(id);
    if (index < 0 || index >= static_cast<int>(t->keys.size()))
      return Error{"take '" + t->name + "': no key " + std::to_string(index + 1)};
    TakeKey k = t->keys[index];
    k.time = to;
    if (Status s = rec.insert_key(id, std::move(k)); !s) return Error{s.error()};
    return Report{seconds_text("copied the key to", to), {}};
  });
}

void record_pose_edit(Document& doc, PuppetSession& puppet) {
  doc.undo.push({EditKind::kPose, [&puppet] { return puppet.undo(); }, [&puppet] { return puppet.redo(); }});
}

}  // namespace tangible::app
