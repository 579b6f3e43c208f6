#include "app/gui/instructions_panel.h"

#include <imgui.h>

#include <algorithm>
#include <filesystem>

#include "app/gui/layout_check.h"
#include "app/gui/ui_script.h"
#include "app/instructions_export.h"
#include "app/part_names.h"
#include "render/device_renderer.h"
#include "render/instruction_step_views.h"
#include "render/instruction_views.h"

namespace tangible::app {

// Draws the current step into the 3D view; idle unless the panel was drawn this frame or the last one.
class InstructionsPass : public render::DrawPass {
 public:
  const char* name() const override { return "instructions"; }
  void draw(const render::FrameContext& frame) override {
    if (ImGui::GetFrameCount() - last_frame > 1 || !device) return;
    if (on_character) {
      device->draw(frame, view);
      return;
    }
    // Device alone: clear the view's rectangle and draw with the panel's own camera.
    GLint vp[4];
    glGetIntegerv(GL_VIEWPORT, vp);
    glEnable(GL_SCISSOR_TEST);
    glScissor(vp[0], vp[1], vp[2], vp[3]);
    glClearColor(0.93f, 0.93f, 0.92f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    device->draw(
        render::SceneRenderer::make_frame(camera, frame.width, frame.height, frame.pixel_scale, frame.time),
        view);
  }
  std::shared_ptr<render::DeviceRenderer> device;
  render::DeviceView view;
  render::OrbitCamera camera;
  bool on_character = false;
  int last_frame = -10;
};

InstructionsPanelState::~InstructionsPanelState() = default;

namespace {

void rebuild(InstructionsPanelState& s, Workspace& ws) {
  s.plan_seen = &*ws.plan;
  s.plan_parts_seen = ws.plan->parts.size();
  s.error.clear();
  s.steps.reset();
  s.layout.reset();
  s.step = 0;
  s.view_for_step = -1;
  AssemblyOptions named;  // bones named for people (part_names.h): "left upper leg", not "node11"
  named.bone_names = bone_labels(ws.rig().skeleton);
  auto steps = assembly_steps(*ws.plan, &ws.rig().skeleton, named);
  if (!steps) {
    s.error = steps.error();
    return;
  }
  auto layout = device_layout(*ws.plan, {}, render::base_frame_for_rig(*ws.plan, &ws.rig()));
  if (!layout) {
    s.error = layout.error();
    return;
  }
  auto device = render::DeviceRenderer::create(*ws.plan);
  if (!device) {
    s.error = device.error();
    return;
  }
  s.steps = std::move(*steps);
  s.layout = std::move(*layout);
  if (!s.pass) {
    s.pass = std::make_shared<InstructionsPass>();
    ws.renderer.add_pass(s.pass);
  }
  s.pass->device = std::move(*device);
}

// Where the box lands on screen: the smallest and largest normalised device coordinates of its corners (x,
// y).
std::pair<glm::vec2, glm::vec2> screen_extent(const render::OrbitCamera& cam, float aspect,
                                              const std::pair<glm::vec3, glm::vec3>& b) {
  const glm::mat4 m = cam.projection(aspect) * cam.view();
  glm::vec2 lo(1e9f), hi(-1e9f);
  for (int i = 0; i < 8; ++i) {
    const glm::vec4 c = m * glm::vec4((i & 1) ? b.second.x : b.first.x, (i & 2) ? b.second.y : b.first.y,
                                      (i & 4) ? b.second.z : b.first.z, 1.0f);
    const glm::vec2 ndc = glm::vec2(c) / std::max(c.w, 1e-6f);
    lo = glm::min(lo, ndc);
    hi = glm::max(hi, ndc);
  }
  return {lo, hi};
}

}  // namespace

render::OrbitCamera step_camera(const render::DeviceRenderer& device, const render::DeviceView& view, float yaw,
                                float pitch, float aspect) {
  render::OrbitCamera cam = render::frame_step(device, view, yaw, pitch, aspect);
  // No closer than a 6 cm box needs, so a single small part does not fill the whole view.
  render::OrbitCamera least = cam;
  least.frame(cam.target - glm::vec3(0.03f), cam.target + glm::vec3(0.03f), aspect);
  if (least.distance > cam.distance) {
    cam.distance = least.distance;
    cam.near_plane = std::min(cam.near_plane, least.near_plane);
    cam.far_plane = std::max(cam.far_plane, least.far_plane);
  }
  return cam;
}

namespace {

// The booklet export, as `tangible instructions` does.
void draw_instructions_export(InstructionsPanelState& s, Workspace& ws) {
  if (s.export_dir.empty() || s.export_for != ws.rig().source_path) {
    // Beside the user's character, or in the per-user folder for the bundled ones (app/output_location.h).
    const std::filesystem::path src(ws.rig().source_path);
    s.export_dir =
        (std::filesystem::path(ws.output_folder()) / (src.stem().string() + "-instructions")).string();
    s.export_for = ws.rig().source_path;
    s.status.clear();
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", s.export_dir.c_str());
  if (ImGui::InputText("Folder", buf, sizeof buf)) s.export_dir = buf;
  if (ImGui::Button("Export booklet")) {
    auto r = export_instructions(
        *ws.plan, &ws.rig(), std::filesystem::path(ws.rig().source_path).filename().string(), s.export_dir);
    s.status = r ? "Wrote " + r->index_path + " (" + std::to_string(r->images) + " pictures)" : r.error();
    ws.status_line = s.status;
  }
  if (!s.status.empty()) ImGui::TextWrapped("%s", s.status.c_str());
}

// The 3D view for this frame: the step's device beside the character, or alone from the step's camera.
void update_instructions_view(InstructionsPanelState& s, Workspace& ws, const AssemblyInstructions& ins) {
  const int count = static_cast<int>(ins.steps.size());
  InstructionsPass& pass = *s.pass;
  pass.last_frame = ImGui::GetFrameCount();
  pass.on_character = s.show_on_character;
  if (s.show_on_character) {
    const glm::mat4 model =
        render::device_beside_character(*s.layout, ws.scene().bounds_min(), ws.scene().bounds_max());
    pass.view = render::step_view(*ws.plan, ins, s.step, *s.layout, model);
    // Lines for the parts shown so far (the highlighted one is drawn out of its outlet, its line too).
    pass.view.links = render::bone_links(*pass.device, *s.layout, model, ws.rig(), &pass.view.states);
    if (s.frame_on_character) {
      // The character and the whole device beside it, in the 3D view's shape.
      render::DeviceView whole = pass.view;
      whole.states.clear();
      const auto device = render::view_bounds(whole, *ws.plan);
      ws.camera.frame(glm::min(device.first, ws.scene().bounds_min()),
                      glm::max(device.second, ws.scene().bounds_max()), ws.view_aspect);
      s.frame_on_character = false;
    }
    if (ScriptRegistry& r = script_registry(); r.active()) {
      // Whether every part of the device is inside the 3D view (normalised device coordinates within +-1).
      render::DeviceView whole = pass.view;
      whole.states.clear();
      const auto e = screen_extent(ws.camera, ws.view_aspect, render::view_bounds(whole, *ws.plan));
      r.publish("instructions.device_in_view",
                e.first.x >= -1.0f && e.first.y >= -1.0f && e.second.x <= 1.0f && e.second.y <= 1.0f);
    }
  } else {
    const glm::mat4 model = glm::mat4(glm::vec4(0.001f, 0, 0, 0), glm::vec4(0, 0.001f, 0, 0),
                                      glm::vec4(0, 0, 0.001f, 0), glm::vec4(0, 0, 0, 1));
    pass.view = render::step_view(*ws.plan, ins, s.step, *s.layout, model);
    if (s.view_for_step != s.step && count > 0) {
      // A new step: turn to where its new part shows best (the previous turn preferred), at zoom 1.
      auto choice = render::choose_step_view(*pass.device, pass.view, ins.steps[s.step].part, ws.view_aspect,
                                             s.yaw, s.chosen_pitch);
      if (choice) {
        s.yaw = s.chosen_yaw = choice->yaw;
        s.pitch = s.chosen_pitch_of_step = choice->pitch;
        s.zoom = 1.0f;
      }
      s.view_for_step = s.step;
    }
    pass.camera = step_camera(*pass.device, pass.view, s.yaw, s.pitch, ws.view_aspect);
    pass.camera.distance /= s.zoom;
    if (ScriptRegistry& r = script_registry(); r.active() && count > 0) {
      // How much of the view the step's part and the part it plugs into fill (1 = the whole height or width).
      render::DeviceView focus = pass.view;
      const AssemblyStep& st = ins.steps[s.step];
      for (size_t i = 0; i < focus.states.size(); ++i)
        if (static_cast<int>(i) != st.part && static_cast<int>(i) != st.parent_part)
          focus.states[i] = render::PartState::kHidden;
      const auto e = screen_extent(pass.camera, ws.view_aspect, render::view_bounds(focus, *ws.plan));
      r.publish("instructions.focus_fill",
                static_cast<double>(std::max(e.second.x - e.first.x, e.second.y - e.first.y) / 2.0f));
      // The new part's visible share and whether every part is inside, from an id picture of this camera in
      // the view's shape (render/instruction_step_views.h).
      const int h = 200, w = std::clamp(static_cast<int>(h * ws.view_aspect), 50, 800);
      if (auto seen = render::measure_step_view(*pass.device, pass.view, st.part, pass.camera, w, h)) {
        r.publish("instructions.new_part_visible", seen->fraction);
        r.publish("instructions.parts_inside", seen->all_inside);
      }
    }
  }
}

}  // namespace

void draw_instructions_panel(InstructionsPanelState& s, Workspace& ws) {
  if (ws.has_character() && morph_only(ws.rig())) {
    ImGui::TextWrapped("No device to assemble: this character has only blend shapes (no skin). Drive them in "
                       "the Blend shapes tab.");
    return;
  }
  if (!ws.has_character() || !ws.plan) {
    ImGui::TextWrapped(
        "No device yet: design one in the Reduce tab, then its assembly instructions appear here.");
    return;
  }
  if (s.plan_seen != &*ws.plan || s.plan_parts_seen != ws.plan->parts.size()) rebuild(s, ws);
  if (!s.error.empty() || !s.steps || !s.pass) {
    ImGui::TextWrapped("Cannot make instructions: %s", s.error.c_str());
    return;
  }
  const AssemblyInstructions& ins = *s.steps;
  const int count = static_cast<int>(ins.steps.size());
  s.step = std::clamp(s.step, 0, std::max(count - 1, 0));

  ImGui::TextUnformatted("Bill of parts");
  for (const BillLine& line : ins.bill)
    if (line.count > 0)
      ImGui::BulletText("%d %s%s (kit: %d)", line.count, line.kind_name.c_str(), line.count > 1 ? "s" : "",
                        line.in_kit);
  ImGui::Separator();
  const int step_before = s.step;
  if (ImGui::Button("< Previous") && s.step > 0) --s.step;
  ImGui::SameLine();
  ImGui::Text("Step %d of %d", s.step + 1, count);
  ImGui::SameLine();
  if (ImGui::Button("Next >") && s.step + 1 < count) ++s.step;
  if (count > 0) {
    const AssemblyStep& st = ins.steps[s.step];
    ImGui::TextColored(ImVec4(1.0f, 0.62f, 0.2f, 1.0f), "%s",
                       part_display_name(*ws.plan, st.part, &ws.rig().skeleton).c_str());
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(st.text.c_str());
    if (st.set_rest) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", st.rest_text.c_str());
    ImGui::PopTextWrapPos();
  }
  if (ImGui::Checkbox("Show on character", &s.show_on_character) && s.show_on_character)
    s.frame_on_character = true;
  if (!s.show_on_character) {
    if (ImGui::Button("Rotate left")) s.yaw += 0.4f;
    ImGui::SameLine();
    if (ImGui::Button("Rotate right")) s.yaw -= 0.4f;
    ImGui::SameLine();
    if (ImGui::Button("Reset view")) s.yaw = s.chosen_yaw, s.pitch = s.chosen_pitch_of_step, s.zoom = 1.0f;
    ImGui::SliderAngle("Turn", &s.yaw, -180.0f, 180.0f);
    ImGui::SliderAngle("Tilt", &s.pitch, -80.0f, 80.0f);
    ImGui::SliderFloat("Zoom", &s.zoom, 0.4f, 2.5f);
  }
  // The step list: one row per step, wrapped to the panel; the current step on an orange band.
  const bool step_changed = s.step != step_before;
  if (ImGui::BeginListBox("##steps", ImVec2(-FLT_MIN, 8 * ImGui::GetTextLineHeightWithSpacing()))) {
    for (int i = 0; i < count; ++i) {
      const AssemblyStep& st = ins.steps[i];
      const std::string row =
          std::to_string(i + 1) + ". " + part_display_name(*ws.plan, st.part, &ws.rig().skeleton);
      const bool current = i == s.step;
      ImGui::PushID(i);
      if (current) {
        ImGui::PushStyleColor(ImGuiCol_Header, ImVec4(0.85f, 0.45f, 0.1f, 1.0f));
        ImGui::PushStyleColor(ImGuiCol_HeaderHovered, ImVec4(0.95f, 0.55f, 0.15f, 1.0f));
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 1, 1, 1));
      }
      if (ImGui::Selectable(row.c_str(), current)) s.step = i;
      if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
        ImGui::TextUnformatted(st.text.c_str());
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
      }
      if (current) {
        ImGui::PopStyleColor(3);
        if (step_changed) ImGui::SetScrollHereY(0.5f);
      }
      ImGui::PopID();
    }
    layout_check_window("Instructions/steps");
    ImGui::EndListBox();
  }

  draw_instructions_export(s, ws);
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("instructions.step", static_cast<double>(s.step + 1));
    r.publish(
        "instructions.current",
        count > 0 ? part_display_name(*ws.plan, ins.steps[s.step].part, &ws.rig().skeleton) : std::string());
    r.publish("instructions.text", count > 0 ? ins.steps[s.step].text : std::string());
    r.publish("instructions.export_dir", s.export_dir);
    r.publish("instructions.status", s.status);
  }

  update_instructions_view(s, ws, ins);
}

}  // namespace tangible::app
