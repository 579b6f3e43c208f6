// InputQueue: the window's GLFW input callbacks, so that no press or release is lost between two frames.
// Dear ImGui 1.86 reads the mouse buttons and the keys as a state at the start of each frame: a key pressed
// and released within one frame (a 1-ms tap) never reaches it, nor the second click of two within one frame.
// So button and key events are queued and handed to ImGui's GLFW backend one change per button or key per
// frame, in the order they came; each press and each release is then seen in a frame of its own. Characters,
// the wheel, focus and the cursor entering go straight through. Every event also counts as "something
// happened" for the frame pacing (frame_pacing.h).
#pragma once

#include <cstdint>
#include <deque>

struct GLFWwindow;

namespace tangible::app {

class InputQueue {
 public:
  // Installs the callbacks on `window` (call before ImGui_ImplGlfw_InitForOpenGL(window, false): the
  // backend's own callbacks are not installed, these call them). One queue per process (GLFW callbacks are
  // plain functions); `window` outlives it.
  explicit InputQueue(GLFWwindow* window);
  ~InputQueue();
  InputQueue(const InputQueue&) = delete;
  InputQueue& operator=(const InputQueue&) = delete;

  // Before ImGui_ImplGlfw_NewFrame: hands this frame's share of the queued events to the backend. After it
  // (the backend's NewFrame polls the buttons' current state): sets io.MouseDown to the delivered state.
  void deliver();
  void after_backend_new_frame();

  bool pending() const { return !queue_.empty(); }  // events left for the next frames
  uint64_t events() const { return events_; }       // every input or window event so far (a counter)

  // The callbacks (public for the plain-function trampolines).
  struct Event {
    bool mouse = false;  // a mouse button, else a key
    int code = 0;        // GLFW button or key
    int scancode = 0, action = 0, mods = 0;
  };
  void push(const Event& e);
  void count() { ++events_; }

 private:
  GLFWwindow* window_;
  std::deque<Event> queue_;
  bool buttons_[5] = {};  // the delivered state of each mouse button
  uint64_t events_ = 0;
};

}  // namespace tangible::app
