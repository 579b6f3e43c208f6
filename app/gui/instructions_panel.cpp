#include "app/gui/instructions_panel.h"

#include <filesystem>

#include <imgui.h>

#include "app/instructions_export.h"
#include "render/device_renderer.h"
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
    device->draw(render::SceneRenderer::make_frame(camera, frame.width, frame.height, frame.pixel_scale, frame.time),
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
  auto steps = assembly_steps(*ws.plan, &ws.rig().skeleton);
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

}  // namespace

void draw_instructions_panel(InstructionsPanelState& s, Workspace& ws) {
  if (!ws.has_character() || !ws.plan) {
    ImGui::TextWrapped("No device yet: design one in the Reduce tab, then its assembly instructions appear here.");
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
    if (line.count > 0) ImGui::BulletText("%d %s%s (kit: %d)", line.count, line.kind_name.c_str(),
                                          line.count > 1 ? "s" : "", line.in_kit);
  ImGui::Separator();
  if (ImGui::Button("< Previous") && s.step > 0) --s.step;
  ImGui::SameLine();
  ImGui::Text("Step %d of %d", s.step + 1, count);
  ImGui::SameLine();
  if (ImGui::Button("Next >") && s.step + 1 < count) ++s.step;
  if (count > 0) {
    const AssemblyStep& st = ins.steps[s.step];
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(st.text.c_str());
    if (st.set_rest) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", st.rest_text.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Checkbox("Show on character", &s.show_on_character);
  if (!s.show_on_character) {
    if (ImGui::Button("Rotate left")) s.yaw += 0.4f;
    ImGui::SameLine();
    if (ImGui::Button("Rotate right")) s.yaw -= 0.4f;
    ImGui::SliderAngle("Turn", &s.yaw, -180.0f, 180.0f);
    ImGui::SliderAngle("Tilt", &s.pitch, -80.0f, 80.0f);
    ImGui::SliderFloat("Zoom", &s.zoom, 0.4f, 2.5f);
  }
  if (ImGui::BeginListBox("##steps", ImVec2(-FLT_MIN, 8 * ImGui::GetTextLineHeightWithSpacing()))) {
    for (int i = 0; i < count; ++i) {
      const std::string row = std::to_string(i + 1) + ". " + ins.steps[i].label + "  " + ins.steps[i].text;
      if (ImGui::Selectable(row.c_str(), i == s.step)) s.step = i;
    }
    ImGui::EndListBox();
  }

  // Export, as `tangible instructions` does.
  if (s.export_dir.empty()) {
    const std::filesystem::path src(ws.rig().source_path);
    s.export_dir = (src.parent_path() / (src.stem().string() + "-instructions")).string();
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", s.export_dir.c_str());
  if (ImGui::InputText("Folder", buf, sizeof buf)) s.export_dir = buf;
  if (ImGui::Button("Export booklet")) {
    auto r = export_instructions(*ws.plan, &ws.rig(), std::filesystem::path(ws.rig().source_path).filename().string(),
                                 s.export_dir);
    s.status = r ? "Wrote " + r->index_path + " (" + std::to_string(r->images) + " pictures)" : r.error();
    ws.status_line = s.status;
  }
  if (!s.status.empty()) ImGui::TextWrapped("%s", s.status.c_str());

  // The view for this frame.
  InstructionsPass& pass = *s.pass;
  pass.last_frame = ImGui::GetFrameCount();
  pass.on_character = s.show_on_character;
  if (s.show_on_character) {
    const glm::mat4 model =
        render::device_beside_character(*s.layout, ws.scene().bounds_min(), ws.scene().bounds_max());
    pass.view = render::step_view(*ws.plan, ins, s.step, *s.layout, model);
    // Lines for the parts shown so far (the highlighted one is drawn out of its outlet, its line too).
    pass.view.links = render::bone_links(*pass.device, *s.layout, model, ws.rig(), &pass.view.states);
  } else {
    const glm::mat4 model = glm::mat4(glm::vec4(0.001f, 0, 0, 0), glm::vec4(0, 0.001f, 0, 0),
                                      glm::vec4(0, 0, 0.001f, 0), glm::vec4(0, 0, 0, 1));
    pass.view = render::step_view(*ws.plan, ins, s.step, *s.layout, model);
    render::DeviceView whole = pass.view;
    whole.states.clear();
    auto b = render::view_bounds(pass.view, *ws.plan);
    const auto all = render::view_bounds(whole, *ws.plan);
    b = {glm::min(b.first, all.first), glm::max(b.second, all.second)};
    pass.camera = render::camera_for(b, s.yaw, s.pitch);
    pass.camera.distance /= s.zoom;
  }
}

}  // namespace tangible::app
