// The window loop: GLFW window (resizable, high-DPI aware), ImGui frame, panels, 3D view, screenshot and
// frame-time benchmark. See README.md in this folder for the panel layout.
#include "app/gui/gui_app.h"

#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "app/assets_dir.h"
#include "app/gui/panels.h"
#include "app/gui/workspace.h"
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

// Mouse and keys over the 3D view: left drag orbits, right/middle (or shift+left) drag pans, wheel zooms,
// F frames the character, arrow keys orbit.
void viewport_input(Workspace& ws, float view_height_points) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureMouse) {
    const bool pan = ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2) || (ImGui::IsMouseDown(0) && io.KeyShift);
    if (pan)
      ws.camera.pan(io.MouseDelta.x, io.MouseDelta.y, view_height_points);
    else if (ImGui::IsMouseDown(0))
      ws.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
    if (io.MouseWheel != 0.0f) ws.camera.zoom(io.MouseWheel);
  }
  if (!io.WantCaptureKeyboard) {
    if (ImGui::IsKeyPressed('F')) ws.frame_camera();
    const float step = 6.0f;
    if (ImGui::IsKeyDown(GLFW_KEY_LEFT)) ws.camera.orbit(-step, 0);
    if (ImGui::IsKeyDown(GLFW_KEY_RIGHT)) ws.camera.orbit(step, 0);
    if (ImGui::IsKeyDown(GLFW_KEY_UP)) ws.camera.orbit(0, step);
    if (ImGui::IsKeyDown(GLFW_KEY_DOWN)) ws.camera.orbit(0, -step);
  }
}

// ImGui draws glyphs and panel backgrounds at whole pixels from a font atlas rasterised at the drawn size, so
// bilinear sampling (the backend's default) gives the same pixels as nearest at four times the texture reads,
// per pixel of every panel, on a software renderer. The atlas exists after the first NewFrame.
void nearest_font_sampling(const ImGuiIO& io) {
  const auto texture = static_cast<GLuint>(reinterpret_cast<intptr_t>(io.Fonts->TexID));
  if (texture == 0) return;
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace

int run_gui(const MainJobOptions& options) {
  // Mesa's software renderer allocates and frees multi-megabyte buffers every frame; with glibc's defaults
  // the heap top is trimmed and grown again each time, and the page faults that follow cost more than the
  // drawing (seen as 3x the UI thread's time in some layouts). Keep that memory instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "tangible: cannot open a window (no display?)\n");
    return 1;
  }
  const bool bench = options.bench_frames > 0;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  // Benchmarks measure exactly 1280x800 framebuffer pixels; otherwise the window follows the monitor's scale.
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, bench ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(1280, 800, "Tangible", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "tangible: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(bench || !options.screenshot.empty() ? 0 : 1);
  glfwSetDropCallback(window, on_drop);

  float xscale = 1.0f, yscale = 1.0f;
  glfwGetWindowContentScale(window, &xscale, &yscale);
  const float ui_scale = std::clamp(std::max(xscale, yscale), 1.0f, 4.0f);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // fixed layout: nothing to remember
  ImGui::StyleColorsDark();
  ImGui::GetStyle().ScaleAllSizes(ui_scale);
  ImFontConfig font;
  font.SizePixels = 13.0f * ui_scale;
  io.Fonts->AddFontDefault(&font);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int status = 0;
  {
    Workspace ws;
    UiState ui;
    ui.ui_scale = ui_scale;
    const std::string file = options.file.empty() ? demo_character_path() : options.file;
    ws.open(file);

    std::vector<double> frame_ms;
    double cpu_at_warmup = 0.0;  // process CPU seconds (all threads, llvmpipe's included)
    const auto cpu_seconds = [] {
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    };
    const auto thread_cpu_seconds = [] {
      timespec t{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    };
    double main_cpu_at_warmup = 0.0;  // this (the UI) thread only: the rest is llvmpipe's raster threads
    // Wall-time split of each measured frame, in the order the loop runs them (milliseconds).
    enum Phase { kUpdate, kUiBuild, kScene, kUiDraw, kPresent, kPhases };
    static const char* const kPhaseNames[kPhases] = {"pose update", "UI build", "scene draw calls",
                                                     "UI draw calls", "raster+swap"};
    std::vector<double> phase_ms[kPhases];
    const auto phase_clock = [] { return std::chrono::steady_clock::now(); };
    const auto ms_between = [](auto a, auto b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    const int warmup = 10;
    int frame = 0, frames_since_ready = 0;
    bool reduction_started = false;
    auto last = std::chrono::steady_clock::now();
    const auto started = last;
    while (!glfwWindowShouldClose(window) && !ui.quit) {
      const auto t0 = std::chrono::steady_clock::now();
      const double dt = std::min(std::chrono::duration<double>(t0 - last).count(), 0.1);
      last = t0;
      glfwPollEvents();
      if (!g_dropped.empty()) {
        ws.open(g_dropped.front());
        g_dropped.clear();
      }
      // Scripted UI action for tests and docs: press Reduce once the window is up.
      if (options.auto_reduce && !reduction_started && frame == 2) {
        ui.select_tab = 2;
        reduction_started = ws.start_reduction();
        if (!reduction_started) std::fprintf(stderr, "tangible: reduce: %s\n", ws.reduction_error.c_str());
      }
      ws.poll_reduction();
      if (frames_since_ready == 1 && !options.tab.empty()) {
        static const char* const kTabs[] = {"inspect", "kit", "reduce", "instructions", "live"};
        for (int i = 0; i < 5; ++i)
          if (options.tab == kTabs[i]) ui.select_tab = i;
      }
      const auto t_update = phase_clock();
      ws.update(bench ? 1.0 / 60.0 : dt);
      update_live(ui.live, ws, bench ? 1.0 / 60.0 : dt);  // the live pose overrides the workspace's pose
      const auto t_ui = phase_clock();

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      draw_menu_bar(ws, ui);
      draw_side_panel(ws, ui);
      draw_timeline(ws, ui);
      const ImGuiViewport* vp = ImGui::GetMainViewport();
      const float left_pt = ui.side_panel_width * ui.ui_scale;
      const float bottom_pt = ui.timeline_height * ui.ui_scale;
      const float top_pt = vp->WorkPos.y - vp->Pos.y;
      viewport_input(ws, std::max(vp->Size.y - top_pt - bottom_pt, 1.0f));
      ImGui::Render();
      if (frame == 0) nearest_font_sampling(io);
      const auto t_scene = phase_clock();

      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      const float sx = io.DisplaySize.x > 0 ? fb_w / io.DisplaySize.x : 1.0f;
      const float sy = io.DisplaySize.y > 0 ? fb_h / io.DisplaySize.y : 1.0f;
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, fb_w, fb_h);
      glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      if (ws.has_character()) {
        ws.scene().skeleton_pass().enabled = ui.show_skeleton;
        ws.scene().grid_pass().enabled = ui.show_grid;
        ws.scene().mesh_pass().opacity = ui.mesh_opacity;
        const int x = static_cast<int>(left_pt * sx), y = static_cast<int>(bottom_pt * sy);
        const int w = fb_w - x, h = fb_h - y - static_cast<int>(top_pt * sy);
        if (w > 0 && h > 0) ws.view_aspect = static_cast<float>(w) / static_cast<float>(h);
        if (w > 0 && h > 0)
          ws.renderer.render(ws.camera, x, y, w, h, ui.ui_scale * sx,
                             std::chrono::duration<double>(t0 - started).count());
      }
      const auto t_ui_draw = phase_clock();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      const auto t_present = phase_clock();

      // Screenshot: after `frames` frames (counted once an --auto-reduce reduction has finished).
      const bool ready =
          !options.auto_reduce || (reduction_started && !ws.job.running() && !ws.job.finished());
      if (ready) ++frames_since_ready;
      if (!options.screenshot.empty() && frames_since_ready >= std::max(options.frames, 1)) {
        glFinish();
        glReadBuffer(GL_BACK);
        const render::Image image = render::read_framebuffer(fb_w, fb_h);
        if (Status s = render::write_png(options.screenshot, image); !s) {
          std::fprintf(stderr, "tangible: %s\n", s.error().c_str());
          status = 1;
        } else {
          std::fprintf(stderr, "tangible: saved %s (%dx%d)%s%s\n", options.screenshot.c_str(), fb_w, fb_h,
                       ws.load_error.empty() ? "" : "; load error: ", ws.load_error.c_str());
        }
        if (options.auto_reduce && !ws.plan) {
          std::fprintf(stderr, "tangible: reduction gave no plan: %s\n", ws.reduction_error.c_str());
          status = 1;
        }
        break;
      }
      glfwSwapBuffers(window);
      if (bench) {
        glFinish();
        const auto t_end = phase_clock();
        const double ms = ms_between(t0, t_end);
        if (frame == warmup - 1) {
          cpu_at_warmup = cpu_seconds();
          main_cpu_at_warmup = thread_cpu_seconds();
        }
        if (frame >= warmup) {
          frame_ms.push_back(ms);
          const decltype(t0) marks[kPhases + 1] = {t_update, t_ui, t_scene, t_ui_draw, t_present, t_end};
          for (int p = 0; p < kPhases; ++p) phase_ms[p].push_back(ms_between(marks[p], marks[p + 1]));
        }
        if (static_cast<int>(frame_ms.size()) >= options.bench_frames) break;
      }
      ++frame;
    }
    if (bench && !frame_ms.empty()) {
      std::vector<double> sorted = frame_ms;
      std::sort(sorted.begin(), sorted.end());
      const double median = sorted[sorted.size() / 2];
      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      // CPU time per frame tells how much of the wall time is ours when other processes share the cores.
      const double cpu_ms = 1000.0 * (cpu_seconds() - cpu_at_warmup) / static_cast<double>(sorted.size());
      const double main_cpu_ms =
          1000.0 * (thread_cpu_seconds() - main_cpu_at_warmup) / static_cast<double>(sorted.size());
      std::printf(
          "median frame time %.2f ms (%.0f fps) over %zu frames at %dx%d; %.2f ms CPU per frame (all "
          "threads); renderer %s\n",
          median, 1000.0 / median, sorted.size(), fb_w, fb_h, cpu_ms,
          reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
      // Where the time goes: medians of each phase (they need not add up to the median frame exactly).
      // llvmpipe shades vertices inside the draw calls on this thread and rasterises at swap on its own
      // threads.
      std::printf("  per frame: %.2f ms CPU on the UI thread, %.2f ms on llvmpipe's threads; median wall ms:",
                  main_cpu_ms, std::max(cpu_ms - main_cpu_ms, 0.0));
      for (int p = 0; p < kPhases; ++p) {
        std::vector<double>& v = phase_ms[p];
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        std::printf("%s %s %.2f", p ? "," : "", kPhaseNames[p], v[v.size() / 2]);
      }
      std::printf("\n");
    }
    if (!ws.load_error.empty() && (bench || !options.screenshot.empty())) {
      std::fprintf(stderr, "tangible: error: %s\n", ws.load_error.c_str());
      status = 1;
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}

}  // namespace tangible::app
