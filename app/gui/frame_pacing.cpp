#include "app/gui/frame_pacing.h"

#include <algorithm>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "app/gui/panels.h"

namespace tangible::app {

bool window_moving(const Workspace& ws, const UiState& ui) {
  if (ws.job.running() || ws.job.finished()) return true;  // progress, then the result to take
  if (ws.has_character() && ws.source == PoseSource::kClip && ws.playback.playing && !ws.rig().clips.empty())
    return true;
  const LivePanelState& live = ui.live;
  if (live.reader || live.playing) return true;  // a device or the simulator streaming; a take playing
  if (const Recorder* rec = live.recorder(); rec && rec->recording())
    return true;  // the virtual device's take
  if (ui.puppet.playing) return true;
  if (ImGui::GetCurrentContext()) {
    const ImGuiIO& io = ImGui::GetIO();
    for (bool down : io.MouseDown)
      if (down) return true;  // a drag (orbit, pan, a slider, a puppet handle)
    for (bool down : io.KeysDown)
      if (down) return true;  // a held key (the arrows orbit every frame)
  }
  return false;
}

double clip_only_rate(const Workspace& ws, const UiState& ui) {
  if (!ws.has_character() || ws.source != PoseSource::kClip || !ws.playback.playing) return 0.0;
  const int c = ws.playback.clip;
  if (c < 0 || c >= static_cast<int>(ws.rig().clips.size())) return 0.0;
  if (ws.job.running() || ws.job.finished()) return 0.0;  // the progress bar moves too
  const LivePanelState& live = ui.live;
  if (live.reader || live.playing || ui.puppet.playing) return 0.0;
  if (const Recorder* rec = live.recorder(); rec && rec->recording()) return 0.0;
  if (ImGui::GetCurrentContext()) {
    const ImGuiIO& io = ImGui::GetIO();
    for (bool down : io.MouseDown)
      if (down) return 0.0;
    for (bool down : io.KeysDown)
      if (down) return 0.0;
  }
  const std::vector<double>& t = ws.rig().clips[c].key_times;
  std::vector<double> gaps;
  for (size_t i = 1; i < t.size(); ++i)
    if (t[i] > t[i - 1]) gaps.push_back(t[i] - t[i - 1]);
  if (gaps.empty()) return kMinClipRate;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return std::max(kMinClipRate, 1.0 / gaps[gaps.size() / 2]);
}

FramePacer::FramePacer(double refresh_hz)
    : period_(1.0 / (refresh_hz >= 20.0 && refresh_hz <= 500.0 ? refresh_hz : 60.0)) {}

void FramePacer::wait_and_poll(bool moving, uint64_t events, bool uncapped, double rate_hz) {
  idle_ = false;
  if (uncapped) {
    glfwPollEvents();
    last_frame_ = Clock::now();
    events_seen_ = events;
    return;
  }
  if (moving || events != events_seen_) settle_ = kSettleFrames;
  if (settle_ > 0) {
    --settle_;
    // Where the swap waited for the display this has passed already; else sleep the rest of the period.
    // Input that just arrived is answered at the refresh rate; the clip alone at the rate it needs.
    const double period =
        rate_hz > 0.0 && events == events_seen_ ? std::max(period_, 1.0 / rate_hz) : period_;
    const auto next =
        last_frame_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    if (Clock::now() < next) std::this_thread::sleep_until(next);
    glfwPollEvents();
  } else {
    idle_ = true;
    glfwWaitEventsTimeout(kIdleTimeoutSeconds);
  }
  last_frame_ = Clock::now();
  events_seen_ = events;
}

}  // namespace tangible::app
