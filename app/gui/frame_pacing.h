// Frame pacing: how long the window waits before its next frame, so that it leaves the machine alone.
// - Something moves (a clip or a take playing, a device or the simulator streaming, a drag, a job running, a
//   script step pending, input still queued): the next frame comes at the display's refresh rate. The swap
//   waits for it where vsync works (swap interval 1); where it does not (Xvfb, software GL) the pacer sleeps
//   the rest of the frame period (1 / the monitor's refresh, 60 Hz when unknown).
// - Nothing moves: after a few frames for ImGui to settle (hover, popups opening), the window waits for an
//   event (glfwWaitEventsTimeout), drawing again at the latest after kIdleTimeoutSeconds.
// - Uncapped (--bench-frames, and a running script or screenshot, whose frames are counted, not timed): poll
//   and draw at once.
#pragma once

#include <chrono>
#include <cstdint>

struct GLFWwindow;

namespace tangible::app {

class Workspace;
struct UiState;

// True while something on screen changes without input: the clip player, the Live tab's take playing or a
// device / the simulator streaming, the Pose tab's playback, the reduction job, a mouse button or key held.
bool window_moving(const Workspace& ws, const UiState& ui);

// Frames per second the motion needs when the clip player is the only thing moving: the clip's own key
// rate (1 / the median interval between its key times), at least kMinClipRate (sparse keys are
// interpolated, so they still need a smooth rate), and 0 (no limit: the refresh rate) when anything else
// moves, input is queued, or no clip plays. A clip baked at 24 or 30 keys a second draws at 30 Hz, one baked
// at 60 at 60: the frames in between would only repeat what the keys say.
constexpr double kMinClipRate = 30.0;
double clip_only_rate(const Workspace& ws, const UiState& ui);

class FramePacer {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kIdleTimeoutSeconds = 0.5;  // an idle window still draws twice a second
  static constexpr int kSettleFrames = 3;             // frames drawn after the last event or motion

  // `refresh_hz`: the monitor's refresh (<= 0 or implausible: unknown, then 60).
  explicit FramePacer(double refresh_hz);

  // Waits before the next frame's events and polls them. `moving`: something moves or input is queued;
  // `events`: the input queue's event counter (InputQueue::events), so that a frame follows every event;
  // `uncapped`: poll and draw at once.
  // `rate_hz` > 0: draw at most that often while moving (clip_only_rate), never faster than the refresh.
  void wait_and_poll(bool moving, uint64_t events, bool uncapped, double rate_hz = 0.0);
  bool idle() const { return idle_; }  // the last wait was an idle one (waiting for events)
  double period() const { return period_; }

 private:
  double period_;  // seconds per frame when something moves
  Clock::time_point last_frame_{};
  uint64_t events_seen_ = 0;
  int settle_ = kSettleFrames;
  bool idle_ = false;
};

}  // namespace tangible::app
