// Reduce tab: runs the reduction in the background (progress bar, Cancel), then shows the device: its parts
// on the character (driven bones orange, splitter nodes magenta in the 3D view), the total error against
// the all-rigid error, the device-reached sample poses one by one, and the error-versus-joints curve.
#include <algorithm>
#include <filesystem>
#include <map>

#include <imgui.h>

#include "app/gui/panels.h"

namespace tangible::app {

namespace {

void progress_view(Workspace& ws) {
  const ReductionJob::Progress p = ws.job.progress();
  const float fraction = p.core.total > 0 ? static_cast<float>(p.core.done) / static_cast<float>(p.core.total) : 0.0f;
  char overlay[160];
  std::snprintf(overlay, sizeof overlay, "%s: %s %d/%d", p.stage.c_str(), p.core.phase.c_str(), p.core.done,
                p.core.total);
  ImGui::ProgressBar(std::clamp(fraction, 0.0f, 1.0f), ImVec2(-1, 0), overlay);
  ImGui::Text("best error so far %.4g   (%.0f s)", p.core.current_error, p.seconds);
  if (ImGui::Button("Cancel")) ws.job.cancel();
}

// The error-vs-joints curve drawn directly (axes, polyline, points; the plan's joint count ringed).
void curve_plot(const std::vector<CurvePoint>& curve, int plan_joints, ImVec2 size) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("curve_plot", size);
  const ImU32 axis = IM_COL32(150, 150, 160, 255), line = IM_COL32(90, 170, 255, 255),
              mark = IM_COL32(255, 140, 40, 255);
  draw->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(25, 28, 36, 255));
  const float pad = ImGui::GetFontSize() * 1.6f;
  const ImVec2 o(p0.x + pad, p0.y + size.y - pad);  // plot origin (0 joints, ratio 0)
  const float w = size.x - pad * 1.4f, h = size.y - pad * 1.5f;
  draw->AddLine(o, ImVec2(o.x + w, o.y), axis);
  draw->AddLine(o, ImVec2(o.x, o.y - h), axis);
  const int max_joints = std::max(curve.back().joints, 1);
  const auto at = [&](const CurvePoint& c) {
    return ImVec2(o.x + w * static_cast<float>(c.joints) / static_cast<float>(max_joints),
                  o.y - h * static_cast<float>(std::clamp(c.ratio, 0.0, 1.0)));
  };
  for (size_t i = 1; i < curve.size(); ++i) draw->AddLine(at(curve[i - 1]), at(curve[i]), line, 2.0f);
  for (const CurvePoint& c : curve) {
    draw->AddCircleFilled(at(c), 3.0f, line);
    if (c.joints == plan_joints) draw->AddCircle(at(c), 6.0f, mark, 0, 2.0f);
  }
  draw->AddText(ImVec2(o.x - pad * 0.9f, o.y - h - ImGui::GetFontSize() * 0.5f), axis, "1");
  draw->AddText(ImVec2(o.x - pad * 0.9f, o.y - ImGui::GetFontSize() * 0.5f), axis, "0");
  draw->AddText(ImVec2(o.x - 3, o.y + 2), axis, "0");
  const std::string right = std::to_string(max_joints) + " joints";
  draw->AddText(ImVec2(o.x + w - ImGui::CalcTextSize(right.c_str()).x, o.y + 2), axis, right.c_str());
}

void plan_view(Workspace& ws, UiState& ui) {
  const Plan& plan = *ws.plan;
  const Rig& rig = ws.rig();
  std::map<std::string, int> splitters;
  int phantoms = 0;
  for (const PlanPart& part : plan.parts) {
    if (part.kind != PartKind::kSplitter) continue;
    if (part.phantom) ++phantoms;
    else if (part.splitter_type >= 0 && part.splitter_type < static_cast<int>(plan.kit.splitters.size()))
      ++splitters[plan.kit.splitters[part.splitter_type].name];
  }
  ImGui::Text("Device: %d joints", plan.joint_part_count());
  for (const auto& [name, n] : splitters) ImGui::BulletText("%d x %s splitter", n, name.c_str());
  const double ratio = plan.error_rigid > 0 ? plan.error_total / plan.error_rigid : 0.0;
  ImGui::Text("total error %.4g  (all rigid %.4g, ratio %.3f)", plan.error_total, plan.error_rigid, ratio);
  ImGui::Text("position error %.4g  (rigid %.4g)", plan.position_error_total, plan.position_error_rigid);
  ImGui::TextDisabled("%zu sample poses, reduced in %.1f s", plan.samples.size(), ws.reduction_seconds);

  if (ImGui::TreeNodeEx("Parts", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::BeginTable("parts", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp |
                                          ImGuiTableFlags_ScrollY,
                          ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 8))) {
      ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableSetupColumn("kind", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableSetupColumn("bone / node");
      ImGui::TableHeadersRow();
      for (const PlanPart& part : plan.parts) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const ImVec4 color = part.kind == PartKind::kJoint ? ImVec4(1.0f, 0.55f, 0.15f, 1) : ImVec4(0.95f, 0.3f, 0.9f, 1);
        ImGui::TextColored(color, "%s", part.label.c_str());
        ImGui::TableNextColumn();
        std::string kind = part.kind == PartKind::kJoint ? "joint" : part.phantom ? "phantom" : "splitter";
        if (part.kind == PartKind::kSplitter && !part.phantom && part.splitter_type >= 0 &&
            part.splitter_type < static_cast<int>(plan.kit.splitters.size()))
          kind = plan.kit.splitters[part.splitter_type].name;
        ImGui::TextUnformatted(kind.c_str());
        ImGui::TableNextColumn();
        const bool valid = part.joint >= 0 && part.joint < rig.skeleton.joint_count();
        ImGui::TextUnformatted(valid ? rig.skeleton.names[part.joint].c_str() : "-");
      }
      ImGui::EndTable();
    }
    ImGui::TreePop();
  }

  if (!plan.samples.empty()) {
    bool device = ws.source == PoseSource::kDeviceSample;
    if (ImGui::Checkbox("Show the poses the device reaches", &device))
      ws.source = device ? PoseSource::kDeviceSample : PoseSource::kSample;
    if (device) {
      const int n = static_cast<int>(plan.samples.size());
      int shown = ws.device_sample_cursor + 1;
      ImGui::SetNextItemWidth(-1);
      if (ImGui::SliderInt("##device_sample", &shown, 1, n, "pose %d")) ws.device_sample_cursor = shown - 1;
      const PlanSample& s = plan.samples[std::clamp(ws.device_sample_cursor, 0, n - 1)];
      ImGui::Text("%s at %.2f s: error %.4g", s.clip_name.c_str(), s.time, s.error);
    }
  }

  if (!ws.curve.empty()) {
    ImGui::Text("Error vs joints (0..%d), error / all-rigid error:", ws.curve.back().joints);
    curve_plot(ws.curve, plan.joint_part_count(), ImVec2(ImGui::GetContentRegionAvail().x, 130 * ui.ui_scale));
    if (ImGui::BeginTable("curve", 3, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY,
                          ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 5))) {
      ImGui::TableSetupColumn("joints");
      ImGui::TableSetupColumn("error");
      ImGui::TableSetupColumn("ratio");
      ImGui::TableHeadersRow();
      for (const CurvePoint& p : ws.curve) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%d", p.joints);
        ImGui::TableNextColumn();
        ImGui::Text("%.4g", p.error);
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", p.ratio);
      }
      ImGui::EndTable();
    }
  }
}

}  // namespace

void draw_reduce_tab(Workspace& ws, UiState& ui) {
  const auto used = ws.used_samples();
  ImGui::TextWrapped("Kit: %s, %d joints. %zu sample poses from the ticked clips.", ws.kit.name.c_str(), ws.kit.joints,
                     used.size());
  if (ws.job.running()) {
    progress_view(ws);
  } else {
    ImGui::Checkbox("also compute the error-vs-joints curve", &ws.compute_curve);
    if (ImGui::Button("Reduce", ImVec2(-1, 0))) ws.start_reduction();
  }
  if (!ws.reduction_error.empty()) ImGui::TextColored(ImVec4(1, 0.45f, 0.35f, 1), "%s", ws.reduction_error.c_str());
  ImGui::Separator();
  if (ws.plan) plan_view(ws, ui);
  else if (!ws.job.running()) ImGui::TextDisabled("No device yet: press Reduce.");
  ImGui::Separator();
  if (ImGui::Button("Save project")) ws.save_project();
  ImGui::SameLine();
  ImGui::TextDisabled("%s", std::filesystem::path(ws.project_path()).filename().string().c_str());
}

}  // namespace tangible::app
