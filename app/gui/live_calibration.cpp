#include "app/gui/live_calibration.h"

#include <imgui.h>

#include "app/gui/live_widgets.h"
#include "app/gui/ui_script.h"
#include "core/device/calibration_distance.h"

namespace tangible::app {

namespace {

constexpr const char* kConfirmPopup = "Calibrate far from straight?";

std::vector<SensorReading> joint_readings(const hw::DeviceState& state) {
  std::vector<SensorReading> readings;
  for (const hw::PartState& p : state.parts)
    if (p.attached && p.has_angles) readings.push_back({p.id, p.angles});
  return readings;
}

void store(LivePanelState& s, Workspace& ws, const std::vector<SensorReading>& readings) {
  const Status c = calibrate_straight(ws.calibration, readings);
  s.message = c ? calibration_summary(ws.calibration) + " (Save project keeps it)" : c.error();
  ws.status_line = s.message;
}

}  // namespace

std::string calibrate_blocked_reason(const LivePanelState& s, const hw::DeviceState& state) {
  if (s.source == LiveSource::kSimulator)
    return "The built-in simulator's angles are exact and it is moving through the sample poses: calibrating "
           "it would bend every pose after it, so there is nothing to calibrate.";
  if (joint_readings(state).empty()) return "No joint part sends angles yet.";
  return "";
}

void draw_calibration(LivePanelState& s, Workspace& ws, const hw::DeviceState& state) {
  const std::string why = calibrate_blocked_reason(s, state);
  if (why.empty()) ImGui::TextWrapped("Hold the device straight, then press Calibrate.");
  if (!why.empty()) ImGui::BeginDisabled();
  const bool pressed = ImGui::Button("Calibrate");
  if (!why.empty()) {
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", why.c_str());
    text_disabled_beside(s.source == LiveSource::kSimulator ? "(not for the simulator)" : "(no angles yet)");
  }
  if (pressed && why.empty()) {
    s.calibrate_readings = joint_readings(state);
    const CalibrationDistance d = calibration_distance(ws.calibration, s.calibrate_readings);
    if (d.far()) {
      s.calibrate_question = calibration_distance_message(d);
      ImGui::OpenPopup(kConfirmPopup);
    } else {
      store(s, ws, s.calibrate_readings);
    }
  }
  if (ImGui::BeginPopupModal(kConfirmPopup, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
    ImGui::TextUnformatted(s.calibrate_question.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("Calibrate anyway")) {
      store(s, ws, s.calibrate_readings);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      s.message = "not calibrated";
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (!ws.calibration.parts.empty()) {
    text_wrapped_disabled(calibration_summary(ws.calibration));
    if (ImGui::Button("Reset calibration")) {
      ws.calibration.parts.clear();
      s.message = "calibration reset: the sensors' own zero (Save project keeps it)";
      ws.status_line = s.message;
    }
  }
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("live.calibrate_enabled", why.empty());
    r.publish("live.calibrate_why", why);
    r.publish("live.calibrated_parts", static_cast<double>(ws.calibration.parts.size()));
  }
}

}  // namespace tangible::app
