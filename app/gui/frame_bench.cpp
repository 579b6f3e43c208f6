#include "app/gui/frame_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

#include "render/gl.h"

namespace tangible::app {

namespace {

double process_cpu_seconds() {  // all threads, llvmpipe's included
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double thread_cpu_seconds() {  // this (the UI) thread only: the rest is llvmpipe's raster threads
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double ms_between(FrameBench::Clock::time_point a, FrameBench::Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

void FrameBench::end_frame(Clock::time_point t_end) {
  if (!enabled()) return;
  if (seen_ == warmup_ - 1) {
    cpu_at_warmup_ = process_cpu_seconds();
    main_cpu_at_warmup_ = thread_cpu_seconds();
  }
  if (seen_ >= warmup_) {
    frame_ms_.push_back(ms_between(frame_start_, t_end));
    for (int p = 0; p < kPhases; ++p)
      phase_ms_[p].push_back(ms_between(marks_[p], p + 1 < kPhases ? marks_[p + 1] : t_end));
  }
  ++seen_;
}

void FrameBench::print(int fb_w, int fb_h) const {
  if (frame_ms_.empty()) return;
  static const char* const kNames[kPhases] = {"pose update", "UI build", "scene draw calls", "UI draw calls",
                                              "raster+swap"};
  const double median = median_of(frame_ms_);
  const double n = static_cast<double>(frame_ms_.size());
  // CPU time per frame tells how much of the wall time is ours when other processes share the cores.
  const double cpu_ms = 1000.0 * (process_cpu_seconds() - cpu_at_warmup_) / n;
  const double main_cpu_ms = 1000.0 * (thread_cpu_seconds() - main_cpu_at_warmup_) / n;
  std::printf(
      "median frame time %.2f ms (%.0f fps) over %zu frames at %dx%d; %.2f ms CPU per frame (all threads); "
      "renderer %s\n",
      median, 1000.0 / median, frame_ms_.size(), fb_w, fb_h, cpu_ms,
      reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  // Where the time goes: medians of each phase (they need not add up to the median frame exactly).
  // llvmpipe shades vertices inside the draw calls on this thread and rasterises at swap on its own threads.
  std::printf("  per frame: %.2f ms CPU on the UI thread, %.2f ms on llvmpipe's threads; median wall ms:",
              main_cpu_ms, std::max(cpu_ms - main_cpu_ms, 0.0));
  for (int p = 0; p < kPhases; ++p)
    std::printf("%s %s %.2f", p ? "," : "", kNames[p], median_of(phase_ms_[p]));
  std::printf("\n");
}

}  // namespace tangible::app
