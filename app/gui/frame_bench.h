// FrameBench: the window's --bench-frames measurement. After a warm-up, each frame's wall time and the
// wall time of its phases (pose update, UI build, scene draw calls, UI draw calls, raster+swap), and the
// process's and the UI thread's CPU time; print() gives the median frame time and where it goes.
#pragma once

#include <chrono>
#include <vector>

namespace tangible::app {

class FrameBench {
 public:
  enum Phase { kUpdate, kUiBuild, kScene, kUiDraw, kPresent, kPhases };
  using Clock = std::chrono::steady_clock;

  explicit FrameBench(int frames, int warmup = 10) : frames_(frames), warmup_(warmup) {}
  bool enabled() const { return frames_ > 0; }

  // Call at the start of the frame, at the start of each phase, and after the frame (once the GPU is done).
  void begin_frame(Clock::time_point t) { frame_start_ = t; }
  void phase(Phase p, Clock::time_point t) { marks_[p] = t; }
  void end_frame(Clock::time_point t);
  bool done() const { return static_cast<int>(frame_ms_.size()) >= frames_; }

  // Prints two lines on stdout (needs the GL context for the renderer's name).
  void print(int fb_width, int fb_height) const;

 private:
  int frames_, warmup_;
  int seen_ = 0;
  Clock::time_point frame_start_{}, marks_[kPhases]{};
  std::vector<double> frame_ms_, phase_ms_[kPhases];
  double cpu_at_warmup_ = 0.0, main_cpu_at_warmup_ = 0.0;
};

}  // namespace tangible::app
