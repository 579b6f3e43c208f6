// UndoStack: the one history of a document's edits (the puppet's pose, keyframe keys, ...), in the order
// they were made. Each edit says how to undo and redo itself; a new edit clears what could be redone.
// Belongs to the document (app/model/document.h): opening another character starts an empty one.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace tangible::app {

enum class EditKind { kPose, kKeys, kSamplePoses };

const char* edit_kind_word(EditKind kind);  // "pose", "keys", "sample poses"

struct Edit {
  EditKind kind = EditKind::kPose;
  // Each returns false when the edit no longer applies (its take was deleted): it is then dropped.
  std::function<bool()> undo;
  std::function<bool()> redo;
};

class UndoStack {
 public:
  void push(Edit edit);  // a new edit: clears the redo side
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  // Undoes (redoes) the newest edit; returns "undo (pose)" / "redo (keys)", or "nothing to undo".
  std::string undo();
  std::string redo();
  // Forgets the edits of `kind` (their subject was rebuilt, e.g. the puppet for a new plan).
  void forget(EditKind kind);
  void clear();
  size_t undo_size() const { return undo_.size(); }
  size_t redo_size() const { return redo_.size(); }

 private:
  std::vector<Edit> undo_, redo_;
};

}  // namespace tangible::app
