// The Pose tab's edits of a document, as actions: keys of the keyframe take it edits (made on the first key)
// and the puppet's pose edits, each one step of the document's one undo history (Document::undo).
#pragma once

#include "app/model/document.h"
#include "app/model/report.h"
#include "core/puppet/puppet_session.h"

namespace tangible::app {

// The keyframe take the Pose tab edits, nullptr before its first key (or once it was deleted).
const Take* edited_take(const Document& doc);

// Sets `key` at the cursor (key.time is set to it), as one undo step; the cursor then moves on by
// key_step. Errors: a take is being recorded (Live tab), or the key does not fit the skeleton.
[[nodiscard]] ActionResult set_key_at_cursor(Document& doc, TakeKey key);
// Deletes (moves) key `index` of the edited take, as one undo step. Errors: no such key.
[[nodiscard]] ActionResult delete_key(Document& doc, int index);
[[nodiscard]] ActionResult move_key(Document& doc, int index, double to_seconds);
// Copies key `index` to the cursor (the cursor stays), as one undo step.
[[nodiscard]] ActionResult copy_key_to_cursor(Document& doc, int index);

// Records, as one undo step, the pose edit `puppet` just kept (PuppetSession::end_edit returned true):
// undone and redone by the puppet's own history. `puppet` must outlive the step: when it is rebuilt (a new
// plan), call doc.undo.forget(EditKind::kPose).
void record_pose_edit(Document& doc, PuppetSession& puppet);

}  // namespace tangible::app
