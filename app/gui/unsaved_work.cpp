#include "app/gui/unsaved_work.h"

#include <vector>

namespace tangible::app {

std::string UnsavedWork::describe() const {
  std::vector<std::string> items;
  if (plan) items.push_back("the device plan");
  if (mapping) items.push_back("the blend-shape mapping");
  if (sample_poses) items.push_back("the sample poses posed by hand");
  if (takes > 0) items.push_back(std::to_string(takes) + (takes == 1 ? " recorded take" : " recorded takes"));
  std::string s;
  for (size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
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
