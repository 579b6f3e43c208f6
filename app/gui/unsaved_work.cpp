#include "app/gui/unsaved_work.h"

namespace tangible::app {

std::string UnsavedWork::describe() const {
  std::string s;
  if (plan) s = "the device plan";
  if (mapping) s += std::string(s.empty() ? "" : takes > 0 ? ", " : " and ") + "the blend-shape mapping";
  if (takes > 0) {
    if (!s.empty()) s += " and ";
    s += std::to_string(takes) + (takes == 1 ? " recorded take" : " recorded takes");
  }
  return s;
}

GuardedAction UnsavedWorkGuard::request(GuardedAction action, const std::string& path,
                                        const UnsavedWork& work) {
  if (asking() || action == GuardedAction::kNone) return GuardedAction::kNone;
  path_ = path;
  if (!work.any()) return action;
  pending_ = action;
  work_ = work;
  save_error_.clear();
  return GuardedAction::kNone;
}

GuardedAction UnsavedWorkGuard::finish() {
  const GuardedAction a = pending_;
  pending_ = GuardedAction::kNone;
  work_ = {};
  save_error_.clear();
  return a;
}

GuardedAction UnsavedWorkGuard::discard() { return finish(); }

GuardedAction UnsavedWorkGuard::cancel() {
  finish();
  return GuardedAction::kNone;
}

GuardedAction UnsavedWorkGuard::saved(bool ok, const std::string& error) {
  if (!asking()) return GuardedAction::kNone;
  if (!ok) {
    save_error_ = error.empty() ? "could not save" : error;
    return GuardedAction::kNone;
  }
  return finish();
}

}  // namespace tangible::app
