// Reduce tab: runs the reduction in the background (progress bar, Cancel), then shows the device: its parts
// on the character (driven bones orange, splitter nodes magenta in the 3D view), the total error against
// the all-rigid error, the device-reached sample poses one by one, and the error-versus-joints curve.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/gui/layout_check.h"
#include "app/gui/panels.h"
#include "app/gui/ui_script.h"
#include "app/part_names.h"

namespace tangible::app {

namespace {

// Draws `text` on the current line when it fits in what is left of it, else on the next line.
void same_line_if_fits(const char* text) {
  const float w = ImGui::CalcTextSize(text).x + ImGui::GetStyle().ItemSpacing.x;
  if (ImGui::GetContentRegionAvail().x > w) ImGui::SameLine();
}

void help_marker(const char* text) {
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

// Progress: the named phases in order (done ones grey, the current one orange), one bar that only moves
// forward, and the best complete device's error so far.
void progress_view(Workspace& ws) {
  const ReductionJob::Progress p = ws.job.progress();
  const ReductionProgressView& v = p.view;
  const int phases = v.has_curve() ? ReductionProgressView::kPhaseCount : ReductionProgressView::kCurve;
  for (int i = 0; i < phases; ++i) {
    const std::string label = std::to_string(i + 1) + " " + ReductionProgressView::phase_name(i);
    if (i > 0) {
      same_line_if_fits(("> " + label).c_str());
      ImGui::TextDisabled(">");
      ImGui::SameLine();
    }
    if (i == v.phase())
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "%s", label.c_str());
    else
      ImGui::TextDisabled("%s", label.c_str());
  }
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("reduce.progress_phase", std::string(ReductionProgressView::phase_name(v.phase())));
    r.publish("reduce.progress_fraction", static_cast<double>(v.fraction()));
  }
  char overlay[64];
  std::snprintf(overlay, sizeof overlay, "%s  %d%%", ReductionProgressView::phase_name(v.phase()),
                static_cast<int>(100.0f * v.fraction()));
  ImGui::ProgressBar(v.fraction(), ImVec2(-1, 0), overlay);
  ImGui::TextWrapped("%s (%.0f s)", v.detail().c_str(), p.seconds);
  if (v.device_error() >= 0) {
    ImGui::Text("best complete device so far: error %.4g", v.device_error());
    help_marker(
        "The error of the best device with its joints and splitters in place found so far (lower is "
        "better). Partial figures from inside a phase are not shown: they can rise again when the "
        "splitters are placed.");
  } else {
    ImGui::TextDisabled("device error: known when the first splitter phase ends");
  }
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
    if (part.phantom)
      ++phantoms;
    else if (part.splitter_type >= 0 && part.splitter_type < static_cast<int>(plan.kit.splitters.size()))
      ++splitters[plan.kit.splitters[part.splitter_type].name];
  }
  ImGui::Text("Device: %d joints", plan.joint_part_count());
  for (const auto& [name, n] : splitters) ImGui::BulletText("%d x %s splitter", n, name.c_str());
  const double ratio = plan.error_rigid > 0 ? plan.error_total / plan.error_rigid : 0.0;
  ImGui::Text("error ratio %.3f  (device %.4g / all rigid %.4g)", ratio, plan.error_total, plan.error_rigid);
  help_marker(
      "How far the poses the device reaches are from the character's sample poses, summed over the "
      "poses (the fitted objective, docs/reduction.md), divided by the same with no joints at all (a "
      "statue). 0 = every pose reached, 1 = no better than a statue. Lower is better: the default kit "
      "gives 0.002-0.25 on the test characters; below 0.1 the device follows the animation closely.");
  ImGui::Text("position error %.1f%%  (all rigid %.1f%%)", 100.0 * plan.position_error_total,
              100.0 * plan.position_error_rigid);
  help_marker(
      "Root-mean-square distance of the joints from where the animation puts them, as a percentage "
      "of the character's size (its bind-pose bounding-box diagonal). Lower is better.");
  const double seconds = ws.reduction_seconds > 0 ? ws.reduction_seconds : plan.timings.total_seconds;
  // The plan keeps the sample poses the reduction used: at most Workspace::max_samples of the ticked ones.
  const size_t ticked = ws.used_samples().size();
  char used_text[256];
  if (plan.samples.size() < ticked)
    std::snprintf(
        used_text, sizeof used_text,
        "Reduced in %.1f s from %zu of the %zu sample poses, spread over all of them (the reduction "
        "uses at most %d: change it under \"Sample poses used\").",
        seconds, plan.samples.size(), ticked, ws.max_samples);
  else
    std::snprintf(used_text, sizeof used_text, "Reduced in %.1f s from all %zu sample poses.", seconds,
                  plan.samples.size());
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", used_text);
  ImGui::PopStyleColor();

  if (ScriptRegistry& r = script_registry(); r.active()) {
    std::string names;
    for (size_t i = 0; i < plan.parts.size(); ++i) {
      if (i) names += '\n';  // (not `(i ? "\n" : "") + name`: GCC 12 warns -Wrestrict on that at -O2)
      names += part_display_name(plan, static_cast<int>(i), &rig.skeleton);
    }
    r.publish("reduce.parts", names);
    r.publish("reduce.used_text", std::string(used_text));
    r.publish("reduce.seconds", seconds);
    r.publish("reduce.curve_points", static_cast<double>(ws.curve.size()));
    r.publish("reduce.error_ratio", ratio);
  }
  if (ImGui::TreeNodeEx("Parts", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::BeginTable("parts", 2,
                          ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY,
                          ImVec2(0, ImGui::GetTextLineHeightWithSpacing() * 8))) {
      ImGui::TableSetupColumn("part");
      ImGui::TableSetupColumn("kind", ImGuiTableColumnFlags_WidthFixed);
      // The header row by hand: the part column's explanation is its tooltip (it does not fit the header).
      ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
      ImGui::TableSetColumnIndex(0);
      ImGui::TableHeader("part");
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("joint: the bone it drives; splitter: where it branches");
      ImGui::TableSetColumnIndex(1);
      ImGui::TableHeader("kind");
      for (const PlanPart& part : plan.parts) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const ImVec4 color =
            part.kind == PartKind::kJoint ? ImVec4(1.0f, 0.55f, 0.15f, 1) : ImVec4(0.95f, 0.3f, 0.9f, 1);
        const int index = static_cast<int>(&part - plan.parts.data());
        ImGui::TextColored(color, "%s", part_display_name(plan, index, &rig.skeleton).c_str());
        ImGui::TableNextColumn();
        std::string kind = part.kind == PartKind::kJoint ? "joint" : part.phantom ? "phantom" : "splitter";
        if (part.kind == PartKind::kSplitter && !part.phantom && part.splitter_type >= 0 &&
            part.splitter_type < static_cast<int>(plan.kit.splitters.size()))
          kind = plan.kit.splitters[part.splitter_type].name;
        ImGui::TextUnformatted(kind.c_str());
      }
      layout_check_table("Reduce/parts");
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
      ImGui::Text("%s at %.2f s: error %.3g", s.clip_name.c_str(), s.time, s.error);
    }
  }

  if (!ws.curve.empty()) {
    ImGui::Text("Error vs joints (0..%d), error / all-rigid error:", ws.curve.back().joints);
    curve_plot(ws.curve, plan.joint_part_count(),
               ImVec2(ImGui::GetContentRegionAvail().x, 130 * ui.ui_scale));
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
      layout_check_table("Reduce/curve");
      ImGui::EndTable();
    }
  }
}

}  // namespace

void draw_reduce_tab(Workspace& ws, UiState& ui) {
  if (morph_only(ws.rig())) {
    // No skin: no bone to drive, nothing to reduce (issue 18's morph mode).
    ImGui::TextWrapped(
        "Nothing to reduce: this character has only blend shapes (morph targets, no skin). Map "
        "joints or sliders to them in the Blend shapes tab.");
    if (ImGui::Button("Open Blend shapes")) ui.select_tab = Tab::kBlendShapes;
    if (ScriptRegistry& r = script_registry(); r.active()) r.publish("reduce.morph_only", true);
    return;
  }
  const auto used = ws.used_samples();
  // Where the sample poses come from (Inspect's choice, plus the Pose tab's) and how many of them the
  // reduction takes (Workspace::max_samples), said before it runs, so that the count under its result is no
  // surprise.
  const size_t by_hand = ws.hand_poses().size();
  const char* from = ws.sample_poses.kind == SamplePoseKind::kLibrary ? "the built-in humanoid poses"
                     : ws.sample_poses.kind == SamplePoseKind::kFile  ? "the other file's clips"
                                                                      : "the ticked clips";
  char origin[160], samples_text[384];
  if (by_hand > 0)
    std::snprintf(origin, sizeof origin, "%zu sample poses: %zu from %s, %zu posed by hand (Pose tab)",
                  used.size(), used.size() - by_hand, from, by_hand);
  else
    std::snprintf(origin, sizeof origin, "%zu sample poses from %s", used.size(), from);
  if (ws.max_samples > 0 && used.size() > static_cast<size_t>(ws.max_samples))
    std::snprintf(samples_text, sizeof samples_text,
                  "Kit: %s, %d joints. %s; the reduction uses %d of them, spread over all (more follow the "
                  "animation more closely, and take longer).",
                  ws.kit.name.c_str(), ws.kit.joints, origin, ws.max_samples);
  else
    std::snprintf(samples_text, sizeof samples_text,
                  "Kit: %s, %d joints. %s; the reduction uses all of them.", ws.kit.name.c_str(),
                  ws.kit.joints, origin);
  ImGui::TextWrapped("%s", samples_text);
  if (!ws.job.running()) {
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7.0f);
    if (ImGui::InputInt("Sample poses used", &ws.max_samples, 16, 64))
      ws.max_samples = std::max(ws.max_samples, 0);
    help_marker(
        "The reduction fits the device to at most this many of the sample poses, chosen spread over "
        "all of them (0 = all). More follow the animation more closely and take longer; the command "
        "line's `tangible reduce --max-samples N` is the same setting.");
  }
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("reduce.samples_text", std::string(samples_text));
    r.publish("reduce.sample_poses", static_cast<double>(used.size()));
    r.publish("reduce.hand_poses", static_cast<double>(by_hand));
  }
  if (ws.job.running()) {
    progress_view(ws);
  } else {
    ImGui::Checkbox("also compute the error-vs-joints curve", &ws.compute_curve);
    if (ImGui::Button("Reduce", ImVec2(-1, 0))) ws.start_reduction();
  }
  if (!ws.reduction_error.empty())
    ImGui::TextColored(ImVec4(1, 0.45f, 0.35f, 1), "%s", ws.reduction_error.c_str());
  ImGui::Separator();
  if (ws.plan)
    plan_view(ws, ui);
  else if (!ws.job.running())
    ImGui::TextDisabled("No device yet: press Reduce.");
  ImGui::Separator();
  if (ImGui::Button("Save project")) ws.save_project();
  if (ScriptRegistry& r = script_registry(); r.active()) r.publish("reduce.save_feedback", ws.save_feedback);
  ImGui::SameLine();
  if (!ws.save_feedback.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ws.save_feedback_ok ? ImVec4(0.45f, 0.9f, 0.45f, 1) : ImVec4(1, 0.45f, 0.35f, 1), "%s",
                       ws.save_feedback.c_str());
    ImGui::PopTextWrapPos();
  } else {
    const std::string where = ws.project_path();
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("to %s%s", where.c_str(), ws.plan_unsaved ? " (not saved yet)" : "");
    ImGui::PopTextWrapPos();
  }
}

}  // namespace tangible::app
