// UnsavedWorkGuard: Quit, Open (menu, recent files, a dropped file) and New ask first when work would be
// lost: a plan that is not saved in a project, or takes that are not exported. The window asks
// "save / discard / cancel"; this holds the question and says what to run once it is answered, apart
// from the drawing (menu_bar.cpp draws it), so that the rules can be tested without a window.
#pragma once

#include <string>

namespace tangible::app {

enum class GuardedAction { kNone, kQuit, kOpen, kNew };

struct UnsavedWork {
  bool plan = false;     // a reduction's plan not saved in a project
  int takes = 0;         // live takes not exported
  bool mapping = false;  // a blend-shape mapping edited since the project was saved (saved with the project)
  bool sample_poses = false;  // sample poses added or removed by hand (Pose tab) since the project was saved
  bool any() const { return plan || mapping || sample_poses || takes > 0; }
  bool project() const { return plan || mapping || sample_poses; }  // what Save project keeps
  // "the device plan, the blend-shape mapping and 2 takes", for the question.
  std::string describe() const;
};

class UnsavedWorkGuard {
 public:
  // Asks for `action` (`path`: the file to open). Returns the action to run now: `action` when nothing would
  // be lost, kNone when a question is now pending (or another one already was).
  GuardedAction request(GuardedAction action, const std::string& path, const UnsavedWork& work);

  bool asking() const { return pending_ != GuardedAction::kNone; }
  GuardedAction pending() const { return pending_; }
  const std::string& pending_path() const { return path_; }
  const UnsavedWork& work() const { return work_; }
  const std::string& save_error() const { return save_error_; }

  // Answers. Each returns the action to run now (kNone: nothing); the path stays in pending_path() until
  // the next request.
  GuardedAction discard();
  GuardedAction cancel();
  // After the window tried to save: `saved` false keeps the question open with `error` shown.
  GuardedAction saved(bool saved, const std::string& error);

 private:
  GuardedAction finish();
  GuardedAction pending_ = GuardedAction::kNone;
  std::string path_;
  UnsavedWork work_;
  std::string save_error_;
};

}  // namespace tangible::app
