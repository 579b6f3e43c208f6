#include "app/model/undo_stack.h"

#include <algorithm>

namespace tangible::app {

const char* edit_kind_word(EditKind kind) {
  switch (kind) {
    case EditKind::kPose:
      return "pose";
    case EditKind::kKeys:
      return "keys";
    case EditKind::kSamplePoses:
      return "sample poses";
  }
  return "edit";
}

void UndoStack::push(Edit edit) {
  undo_.push_back(std::move(edit));
  redo_.clear();
}

std::string UndoStack::undo() {
  while (!undo_.empty()) {
    Edit e = std::move(undo_.back());
    undo_.pop_back();
    if (!e.undo()) continue;  // no longer applies: dropped
    const std::string line = std::string("undo (") + edit_kind_word(e.kind) + ")";
    redo_.push_back(std::move(e));
    return line;
  }
  return "nothing to undo";
}

std::string UndoStack::redo() {
  while (!redo_.empty()) {
    Edit e = std::move(redo_.back());
    redo_.pop_back();
    if (!e.redo()) continue;
    const std::string line = std::string("redo (") + edit_kind_word(e.kind) + ")";
    undo_.push_back(std::move(e));
    return line;
  }
  return "nothing to redo";
}

void UndoStack::forget(EditKind kind) {
  const auto of_kind = [kind](const Edit& e) { return e.kind == kind; };
  undo_.erase(std::remove_if(undo_.begin(), undo_.end(), of_kind), undo_.end());
  redo_.erase(std::remove_if(redo_.begin(), redo_.end(), of_kind), redo_.end());
}

void UndoStack::clear() {
  undo_.clear();
  redo_.clear();
}

}  // namespace tangible::app
