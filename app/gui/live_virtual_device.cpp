// The Live tab's virtual device (four angle sliders per joint part) and root placement (live_takes.h).
#include <imgui.h>

#include <algorithm>
#include <numbers>

#include "app/gui/live_takes.h"
#include "app/gui/ui_script.h"
#include "app/part_names.h"

namespace tangible::app {

namespace {

constexpr double kSliderRadiansPerDegree = std::numbers::pi / 180.0;

}  // namespace

void draw_virtual_device(LivePanelState& s, Workspace& ws) {
  if (s.source != LiveSource::kVirtual || !ws.plan || !s.session) return;
  const Plan& plan = *ws.plan;
  if (plan.parts.empty()) return;
  const Skeleton* skeleton = &ws.rig().skeleton;
  if (std::none_of(plan.parts.begin(), plan.parts.end(),
                   [](const PlanPart& p) { return p.kind == PartKind::kJoint; })) {
    ImGui::TextWrapped("Virtual device: the plan has no joint parts, nothing to pose.");
    return;
  }
  ImGui::TextUnformatted("Virtual device: pose a joint part");
  // The picker lists joint parts only and starts on the first one (never a splitter without sliders).
  if (s.selected_part < 0 || s.selected_part >= (int)plan.parts.size() ||
      plan.parts[s.selected_part].kind != PartKind::kJoint)
    s.selected_part = first_joint_part(plan);
  const std::string shown = part_display_name(plan, s.selected_part, skeleton);
  if (ScriptRegistry& r = script_registry(); r.active()) r.publish("live.part_box", shown);
  if (ImGui::BeginCombo("part", shown.c_str())) {
    for (int i = 0; i < (int)plan.parts.size(); ++i)
      if (plan.parts[i].kind == PartKind::kJoint &&
          ImGui::Selectable(part_display_name(plan, i, skeleton).c_str(), i == s.selected_part))
        s.selected_part = i;
    ImGui::EndCombo();
  }
  if (plan.parts[s.selected_part].kind == PartKind::kJoint) {
    JointAngles& a = s.virtual_angles[s.selected_part];
    float deg[4] = {float(a.twist1 / kSliderRadiansPerDegree), float(a.bend_a / kSliderRadiansPerDegree),
                    float(a.bend_b / kSliderRadiansPerDegree), float(a.twist2 / kSliderRadiansPerDegree)};
    const char* names[4] = {"twist 1", "bend a", "bend b", "twist 2"};
    for (int k = 0; k < 4; ++k)
      ImGui::SliderFloat(names[k], &deg[k], k == 1 || k == 2 ? -120.f : -180.f,
                         k == 1 || k == 2 ? 120.f : 180.f, "%.1f deg");
    a = {deg[0] * kSliderRadiansPerDegree, deg[1] * kSliderRadiansPerDegree, deg[2] * kSliderRadiansPerDegree,
         deg[3] * kSliderRadiansPerDegree};
    if (ImGui::Button("Straighten part")) a = {};
  }
}

void draw_root_placement(LivePanelState& s) {
  ImGui::Separator();
  ImGui::TextWrapped("Root placement (the device senses only local rotations)");
  ImGui::DragFloat3("position", s.root_position, 0.01f);
  ImGui::SliderFloat("turn", &s.root_yaw_degrees, -180, 180, "%.0f deg");
  if (s.session) {
    Trs placement;
    placement.translation = Eigen::Vector3d(s.root_position[0], s.root_position[1], s.root_position[2]);
    placement.rotation =
        Eigen::AngleAxisd(s.root_yaw_degrees * kSliderRadiansPerDegree, Eigen::Vector3d::UnitY());
    s.session->set_root_placement(placement);
  }
}

}  // namespace tangible::app
