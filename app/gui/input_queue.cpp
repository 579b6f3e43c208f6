#include "app/gui/input_queue.h"

#include <set>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

namespace tangible::app {

namespace {

InputQueue* g_queue = nullptr;  // the process's one queue (GLFW callbacks are plain functions)

void on_mouse_button(GLFWwindow*, int button, int action, int mods) {
  if (g_queue) g_queue->push({true, button, 0, action, mods});
}
void on_key(GLFWwindow*, int key, int scancode, int action, int mods) {
  if (g_queue) g_queue->push({false, key, scancode, action, mods});
}
void on_scroll(GLFWwindow* w, double x, double y) {
  if (g_queue) g_queue->count();
  ImGui_ImplGlfw_ScrollCallback(w, x, y);
}
void on_char(GLFWwindow* w, unsigned int c) {
  if (g_queue) g_queue->count();
  ImGui_ImplGlfw_CharCallback(w, c);
}
void on_focus(GLFWwindow* w, int focused) {
  if (g_queue) g_queue->count();
  ImGui_ImplGlfw_WindowFocusCallback(w, focused);
}
void on_cursor_enter(GLFWwindow* w, int entered) {
  if (g_queue) g_queue->count();
  ImGui_ImplGlfw_CursorEnterCallback(w, entered);
}
void on_monitor(GLFWmonitor* m, int event) {
  if (g_queue) g_queue->count();
  ImGui_ImplGlfw_MonitorCallback(m, event);
}
void on_cursor_pos(GLFWwindow*, double, double) {  // the backend polls the position: only counted
  if (g_queue) g_queue->count();
}
void on_size(GLFWwindow*, int, int) {
  if (g_queue) g_queue->count();
}
void on_refresh(GLFWwindow*) {
  if (g_queue) g_queue->count();
}

}  // namespace

InputQueue::InputQueue(GLFWwindow* window) : window_(window) {
  g_queue = this;
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetKeyCallback(window, on_key);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetCharCallback(window, on_char);
  glfwSetWindowFocusCallback(window, on_focus);
  glfwSetCursorEnterCallback(window, on_cursor_enter);
  glfwSetMonitorCallback(on_monitor);
  glfwSetCursorPosCallback(window, on_cursor_pos);
  glfwSetFramebufferSizeCallback(window, on_size);
  glfwSetWindowRefreshCallback(window, on_refresh);
}

InputQueue::~InputQueue() {
  glfwSetMouseButtonCallback(window_, nullptr);
  glfwSetKeyCallback(window_, nullptr);
  glfwSetScrollCallback(window_, nullptr);
  glfwSetCharCallback(window_, nullptr);
  glfwSetWindowFocusCallback(window_, nullptr);
  glfwSetCursorEnterCallback(window_, nullptr);
  glfwSetMonitorCallback(nullptr);
  glfwSetCursorPosCallback(window_, nullptr);
  glfwSetFramebufferSizeCallback(window_, nullptr);
  glfwSetWindowRefreshCallback(window_, nullptr);
  g_queue = nullptr;
}

void InputQueue::push(const Event& e) {
  ++events_;
  queue_.push_back(e);
}

void InputQueue::deliver() {
  // In order, until an event would change a button or key that already changed this frame (a repeat
  // changes nothing and always goes).
  std::set<std::pair<bool, int>> changed;
  while (!queue_.empty()) {
    const Event e = queue_.front();
    if (e.action != GLFW_REPEAT && !changed.insert({e.mouse, e.code}).second) break;
    queue_.pop_front();
    if (e.mouse) {
      if (e.code >= 0 && e.code < 5) buttons_[e.code] = e.action == GLFW_PRESS;
      ImGui_ImplGlfw_MouseButtonCallback(window_, e.code, e.action, e.mods);
    } else {
      ImGui_ImplGlfw_KeyCallback(window_, e.code, e.scancode, e.action, e.mods);
    }
  }
}

void InputQueue::after_backend_new_frame() {
  // The backend sets a button down when it is down now or was pressed since; a release still queued would
  // otherwise be hidden by a press after it.
  ImGuiIO& io = ImGui::GetIO();
  for (int b = 0; b < 5; ++b) io.MouseDown[b] = buttons_[b];
}

}  // namespace tangible::app
