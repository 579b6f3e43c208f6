// The window: run_gui opens it (GLFW window, high-DPI aware, ImGui with the TrueType font), runs the frame
// loop (paced events (frame_pacing.h, input_queue.h), panels, 3D view, ImGui, swap), the test hooks
// (--auto-reduce, --tab, --screenshot, --script) and the --bench-frames measurement (frame_bench.h), then
// tears it down. See README.md in this folder.
#include "app/gui/gui_app.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "app/assets_dir.h"
#include "app/gui/frame_bench.h"
#include "app/gui/frame_pacing.h"
#include "app/gui/input_queue.h"
#include "app/gui/layout_check.h"
#include "app/gui/panels.h"
#include "app/gui/shortcuts.h"
#include "app/gui/ui_font.h"
#include "app/gui/ui_script.h"
#include "app/gui/workspace.h"
#include "app/model/session_restore.h"
#include "render/gl.h"
#include "render/image_io.h"
#include "render/render_target.h"

namespace tangible::app {

namespace {

std::vector<std::string> g_dropped;  // filled by the GLFW drop callback, drained once a frame

void on_drop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) g_dropped.emplace_back(paths[i]);
}

void on_glfw_error(int code, const char* message) {
  std::fprintf(stderr, "tangible: GLFW %d: %s\n", code, message);
}

// ---- Window and ImGui: set-up and teardown ----

// Opens the 1280x800 window (times the UI scale when --ui-scale is given) with a GL 3.3 core context, and
// sets `ui_scale`: --ui-scale, else the monitor's content scale (1 under xvfb), 1 for benchmarks.
GLFWwindow* open_window(const MainJobOptions& options, float* ui_scale) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "tangible: cannot open a window (no display?)\n");
    return nullptr;
  }
  const bool bench = options.bench_frames > 0;
  const bool forced = options.ui_scale > 0.0f;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  // Benchmarks measure exactly 1280x800 framebuffer pixels; otherwise the window follows the monitor's scale
  // (or the forced one: a window as a HiDPI monitor of that scale would give).
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, bench || forced ? GLFW_FALSE : GLFW_TRUE);
  const float size_scale = forced && !bench ? options.ui_scale : 1.0f;
  GLFWwindow* window = glfwCreateWindow(static_cast<int>(1280 * size_scale),
                                        static_cast<int>(800 * size_scale), "Tangible", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "tangible: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    return nullptr;
  }
  glfwMakeContextCurrent(window);
  // The display's refresh caps the frame rate (frame_pacing.h sleeps where vsync does not work); benchmarks,
  // scripts and screenshots count frames, not time, and run uncapped.
  glfwSwapInterval(bench || !options.screenshot.empty() || !options.script.empty() ? 0 : 1);
  glfwSetDropCallback(window, on_drop);
  float xscale = 1.0f, yscale = 1.0f;
  glfwGetWindowContentScale(window, &xscale, &yscale);
  *ui_scale = forced ? options.ui_scale : std::clamp(std::max(xscale, yscale), 1.0f, 4.0f);
  return window;
}

void start_imgui(GLFWwindow* window, float ui_scale) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // fixed layout: nothing to remember
  ImGui::StyleColorsDark();
  ImGui::GetStyle().ScaleAllSizes(ui_scale);
  if (load_ui_font(io, ui_scale).empty())
    std::fprintf(stderr, "tangible: no TrueType font found (fonts-dejavu-core): using ImGui's pixel font\n");
  ImGui_ImplGlfw_InitForOpenGL(window, false);  // the input queue (input_queue.h) calls its callbacks
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

void stop_window(GLFWwindow* window) {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
}

// ImGui draws glyphs and panel backgrounds at whole pixels from a font atlas rasterised at the drawn size
// (ui_font.cpp snaps glyphs to pixels), so bilinear sampling (the backend's default) gives the same pixels as
// nearest at four times the texture reads, per pixel of every panel, on a software renderer. The atlas exists
// after the first NewFrame.
void nearest_font_sampling(const ImGuiIO& io) {
  const auto texture = static_cast<GLuint>(reinterpret_cast<intptr_t>(io.Fonts->TexID));
  if (texture == 0) return;
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

// ---- Input over the 3D view ----

// The 3D view's bindings of the shortcut table (shortcuts.h): drags orbit and pan, the wheel zooms, F frames
// the character, arrow keys orbit.
void viewport_input(Workspace& ws, float view_height_points) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureMouse) {
    if (shortcut_down(Shortcut::kPanDrag))
      ws.camera.pan(io.MouseDelta.x, io.MouseDelta.y, view_height_points);
    else if (shortcut_down(Shortcut::kOrbitDrag))
      ws.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (shortcut_down(Shortcut::kZoom)) ws.camera.zoom(io.MouseWheel);
  }
  if (!io.WantCaptureKeyboard) {
    if (shortcut_pressed(Shortcut::kFrame)) ws.frame_camera();
    const float step = 6.0f;
    if (shortcut_down(Shortcut::kOrbitLeft)) ws.camera.orbit(-step, 0);
    if (shortcut_down(Shortcut::kOrbitRight)) ws.camera.orbit(step, 0);
    if (shortcut_down(Shortcut::kOrbitUp)) ws.camera.orbit(0, step);
    if (shortcut_down(Shortcut::kOrbitDown)) ws.camera.orbit(0, -step);
  }
}

// ---- Test hooks: --auto-reduce, --tab, --screenshot, --script ----

class TestHooks {
 public:
  explicit TestHooks(const MainJobOptions& options) : options_(options) {}

  // Loads the --script file; false (message printed) when it cannot be read.
  bool load_script() {
    if (options_.script.empty()) return true;
    auto loaded = UiScript::load(options_.script);
    if (!loaded) {
      std::fprintf(stderr, "tangible: %s\n", loaded.error().c_str());
      return false;
    }
    script_ = std::move(*loaded);
    return true;
  }
  UiScript* script() { return script_.get(); }

  // Before the workspace update: press Reduce at frame 2 (--auto-reduce), pick the --tab once ready.
  void before_update(Workspace& ws, UiState& ui, int frame) {
    if (options_.auto_reduce && !reduction_started_ && frame == 2) {
      ui.select_tab = Tab::kReduce;
      reduction_started_ = ws.start_reduction();
      if (!reduction_started_) std::fprintf(stderr, "tangible: reduce: %s\n", ws.reduction_error.c_str());
    }
    if (frames_since_ready_ == 1 && !options_.tab.empty()) {
      ui.select_tab = tab_from_option(options_.tab);
    }
  }

  // After the frame is drawn (before the swap). True when the loop must end; `status` is then the exit
  // status: the script's outcome, or the --screenshot (saved after `frames` frames, counted once an
  // --auto-reduce reduction has finished).
  bool after_render(Workspace& ws, int fb_w, int fb_h, int* status) {
    if (script_ && !script_->after_render(ws, fb_w, fb_h)) {
      *status = script_->exit_status();
      return true;
    }
    const bool ready =
        !options_.auto_reduce || (reduction_started_ && !ws.job.running() && !ws.job.finished());
    if (ready) ++frames_since_ready_;
    if (options_.screenshot.empty() || frames_since_ready_ < std::max(options_.frames, 1)) return false;
    glFinish();
    glReadBuffer(GL_BACK);
    const render::Image image = render::read_framebuffer(fb_w, fb_h);
    if (Status s = render::write_png(options_.screenshot, image); !s) {
      std::fprintf(stderr, "tangible: %s\n", s.error().c_str());
      *status = 1;
    } else {
      std::fprintf(stderr, "tangible: saved %s (%dx%d)%s%s\n", options_.screenshot.c_str(), fb_w, fb_h,
                   ws.load_error.empty() ? "" : "; load error: ", ws.load_error.c_str());
    }
    if (options_.auto_reduce && !ws.plan) {
      std::fprintf(stderr, "tangible: reduction gave no plan: %s\n", ws.reduction_error.c_str());
      *status = 1;
    }
    return true;
  }

 private:
  const MainJobOptions& options_;
  std::unique_ptr<UiScript> script_;
  bool reduction_started_ = false;
  int frames_since_ready_ = 0;
};

// ---- One frame ----

// Builds the panels (menu bar, side panel, timeline) and handles the 3D view's input: this frame's share of
// the queued input first, then (when a script runs) the script's.
void build_ui(Workspace& ws, UiState& ui, UiScript* script, InputQueue& input) {
  ImGui_ImplOpenGL3_NewFrame();
  input.deliver();
  ImGui_ImplGlfw_NewFrame();
  input.after_backend_new_frame();
  if (script) script->before_imgui_frame(ImGui::GetIO());
  ImGui::NewFrame();
  if (script) script->after_imgui_new_frame();
  close_popup_on_escape();
  draw_menu_bar(ws, ui);
  draw_side_panel(ws, ui);
  draw_timeline(ws, ui);
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top_pt = vp->WorkPos.y - vp->Pos.y;
  viewport_input(ws, std::max(vp->Size.y - top_pt - ui.timeline_height * ui.ui_scale, 1.0f));
  layout_check_frame_end();
  if (script) script->after_widgets(ws);
  ImGui::Render();
}

// Clears the window and draws the 3D view right of the side panel, between the menu bar and the timeline.
void draw_scene(GLFWwindow* window, Workspace& ws, const UiState& ui, double seconds, int* fb_w, int* fb_h) {
  const ImGuiIO& io = ImGui::GetIO();
  glfwGetFramebufferSize(window, fb_w, fb_h);
  const float sx = io.DisplaySize.x > 0 ? *fb_w / io.DisplaySize.x : 1.0f;
  const float sy = io.DisplaySize.y > 0 ? *fb_h / io.DisplaySize.y : 1.0f;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, *fb_w, *fb_h);
  glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!ws.has_character()) return;
  ws.scene().skeleton_pass().enabled = ui.show_skeleton;
  ws.scene().grid_pass().enabled = ui.show_grid;
  ws.scene().mesh_pass().opacity = ui.mesh_opacity;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top_pt = vp->WorkPos.y - vp->Pos.y;
  const int x = static_cast<int>(ui.side_panel_width * ui.ui_scale * sx);
  const int y = static_cast<int>(ui.timeline_height * ui.ui_scale * sy);
  const int w = *fb_w - x, h = *fb_h - y - static_cast<int>(top_pt * sy);
  if (w <= 0 || h <= 0) return;
  ws.view_aspect = static_cast<float>(w) / static_cast<float>(h);
  ws.renderer.render(ws.camera, x, y, w, h, ui.ui_scale * sx, seconds);
}

// The monitor's refresh rate (0 when unknown).
double refresh_rate(GLFWwindow* window) {
  GLFWmonitor* monitor = glfwGetWindowMonitor(window);
  if (!monitor) monitor = glfwGetPrimaryMonitor();
  const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
  return mode ? mode->refreshRate : 0.0;
}

// The loop until Quit (confirmed), the end of a script or screenshot, or the benchmark's last frame. Each
// frame first waits as the pacer says (frame_pacing.h): uncapped for benchmarks, screenshots and script
// steps (but a script's `idle`), else at the refresh rate while something moves and for events when nothing
// does.
int run_frames(GLFWwindow* window, Workspace& ws, UiState& ui, TestHooks& hooks, FrameBench& bench,
               InputQueue& input, const MainJobOptions& options) {
  using Clock = FrameBench::Clock;
  int status = 0;
  int frame = 0;
  FramePacer pacer(refresh_rate(window));
  const bool counted = bench.enabled() || !options.screenshot.empty() || options.auto_reduce;
  auto last = Clock::now();
  const auto started = last;
  while (!ui.quit) {
    const bool uncapped = counted || (hooks.script() && !hooks.script()->idling());
    bench.begin_frame(Clock::now());  // benchmarks are uncapped: the frame time includes polling the events
    const bool queued = input.pending() || !g_dropped.empty();
    pacer.wait_and_poll(window_moving(ws, ui) || queued, input.events(), uncapped,
                        queued ? 0.0 : clip_only_rate(ws, ui));
    const auto t0 = Clock::now();
    const double dt = std::min(std::chrono::duration<double>(t0 - last).count(), 0.1);
    last = t0;
    if (glfwWindowShouldClose(window)) {  // the window's close button: Quit, asking first
      glfwSetWindowShouldClose(window, GLFW_FALSE);
      request_action(ws, ui, GuardedAction::kQuit);
    }
    if (!g_dropped.empty()) {
      request_action(ws, ui, GuardedAction::kOpen, g_dropped.front());
      g_dropped.clear();
    }
    hooks.before_update(ws, ui, frame);
    ws.poll_reduction();
    bench.phase(FrameBench::kUpdate, Clock::now());
    const double step_dt = bench.enabled() || hooks.script() ? 1.0 / 60.0 : dt;  // scripts: the same clock
    ws.update(step_dt);
    update_live(ui.live, ws, step_dt);  // the live pose overrides the workspace's pose
    bench.phase(FrameBench::kUiBuild, Clock::now());
    build_ui(ws, ui, hooks.script(), input);
    if (frame == 0) nearest_font_sampling(ImGui::GetIO());
    bench.phase(FrameBench::kScene, Clock::now());
    int fb_w = 0, fb_h = 0;
    draw_scene(window, ws, ui, std::chrono::duration<double>(t0 - started).count(), &fb_w, &fb_h);
    bench.phase(FrameBench::kUiDraw, Clock::now());
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    bench.phase(FrameBench::kPresent, Clock::now());
    if (hooks.after_render(ws, fb_w, fb_h, &status)) break;
    glfwSwapBuffers(window);
    if (bench.enabled()) {
      glFinish();
      bench.end_frame(Clock::now());
      if (bench.done()) break;
    }
    ++frame;
  }
  return status;
}

}  // namespace

int run_gui(const MainJobOptions& options) {
  // Mesa's software renderer allocates and frees multi-megabyte buffers every frame; with glibc's defaults
  // the heap top is trimmed and grown again each time, and the page faults that follow cost more than the
  // drawing (seen as 3x the UI thread's time in some layouts). Keep that memory instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  float ui_scale = 1.0f;
  GLFWwindow* window = open_window(options, &ui_scale);
  if (!window) return 1;
  int status = 0;
  {
    InputQueue input(window);  // before the backend, whose callbacks it calls
    start_imgui(window, ui_scale);
    Workspace ws;
    UiState ui;
    ui.ui_scale = ui_scale;
    // Session restore: without a file, the last project (or character) opened, else the demo.
    const std::string first = startup_file(options.file, ws.recent.paths(), demo_character_path());
    if (!ws.open(first) && first != options.file && first != demo_character_path())
      ws.open(demo_character_path());
    TestHooks hooks(options);
    FrameBench bench(options.bench_frames);
    if (!hooks.load_script()) {
      status = 1;
    } else {
      status = run_frames(window, ws, ui, hooks, bench, input, options);
      if (bench.enabled()) {
        int fb_w = 0, fb_h = 0;
        glfwGetFramebufferSize(window, &fb_w, &fb_h);
        bench.print(fb_w, fb_h);
      }
      if (!ws.load_error.empty() && (bench.enabled() || !options.screenshot.empty())) {
        std::fprintf(stderr, "tangible: error: %s\n", ws.load_error.c_str());
        status = 1;
      }
    }
  }  // the workspace and the panels' GL resources go before the context
  stop_window(window);
  return status;
}

}  // namespace tangible::app
