#include "app/gui/live_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "app/live_session.h"
#include "hw/device_description.h"
#include "hw/device_simulator.h"
#include "hw/motion.h"
#include "hw/serial_port.h"
#include "hw/serial_reader.h"
#include "hw/simulated_port.h"
#include "io/gltf_animation_export.h"
#include "io/take_journal.h"

namespace tangible::app {

namespace {

void disconnect(LivePanelState& s) {
  if (s.reader) s.reader->stop();
  s.reader.reset();
  s.simulator.reset();
  s.state.reset();
  s.source = LiveSource::kNone;
}

void rebuild_live(LivePanelState& s, Workspace& ws) {
  const Rig* rig = ws.has_character() ? &ws.rig() : nullptr;
  const Plan* plan = ws.plan ? &*ws.plan : nullptr;
  const size_t parts = plan ? plan->parts.size() : 0;
  if (rig == s.built_rig && plan == s.built_plan && parts == s.built_plan_parts) return;
  s.built_rig = rig;
  s.built_plan = plan;
  s.built_plan_parts = parts;
  s.live.reset();
  s.live_error.clear();
  s.recorder.reset();
  s.journal.reset();
  s.recovery_checked = false;
  if (!rig) return;
  s.recorder = std::make_unique<Recorder>(Recorder::for_skeleton(rig->skeleton));
  s.recorder->min_interval = 0.5 * kDeviceFramePeriod;
  s.journal_path = rig->source_path.empty() ? std::string() : rig->source_path + ".takes.journal";
  if (!plan) return;
  auto lp = LivePose::create(*rig, *plan);
  if (!lp.ok()) {
    s.live_error = lp.error();
    return;
  }
  s.live.emplace(std::move(lp.value()));
  s.angles.assign(parts, JointAngles{});
  s.virtual_angles.assign(parts, JointAngles{});
  // The virtual device starts in the plan's bind-pose angles.
  for (size_t i = 0; i < parts; ++i)
    if (plan->parts[i].kind == PartKind::kJoint)
      s.virtual_angles[i] = joint_angles_from_rotation(plan->parts[i].rest_rotation);
}

Status ensure_journal(LivePanelState& s) {
  if (s.journal || s.journal_path.empty() || !s.recorder) return {};
  auto w = io::TakeJournalWriter::create(s.journal_path, s.recorder->joint_count(), s.recorder->root_count(),
                                         s.recorder->snapshot());
  if (!w.ok()) return Error{w.error()};
  s.journal = std::make_unique<io::TakeJournalWriter>(std::move(w.value()));
  return {};
}

void flush_journal(LivePanelState& s) {
  if (!s.recorder || !s.recorder->has_pending_events()) return;
  if (Status st = ensure_journal(s); !st) {
    s.message = st.error();
    return;
  }
  if (s.journal)
    if (Status st = s.journal->append(s.recorder->drain_events()); !st) s.message = st.error();
}

void draw_connect(LivePanelState& s, Workspace& ws) {
  ImGui::TextUnformatted("Device");
  if (s.source == LiveSource::kNone) {
    if (ImGui::Button("List serial ports")) {
      s.ports.clear();
      auto ports = hw::list_serial_ports();
      if (ports.ok())
        for (const auto& p : *ports) s.ports.push_back(p.path);
      else
        s.connect_error = ports.error();
      if (s.ports.empty() && s.connect_error.empty()) s.connect_error = "no serial ports found";
    }
    if (!s.ports.empty()) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(160);
      if (ImGui::BeginCombo("##port",
                            s.ports[std::clamp(s.port_index, 0, (int)s.ports.size() - 1)].c_str())) {
        for (int i = 0; i < (int)s.ports.size(); ++i)
          if (ImGui::Selectable(s.ports[i].c_str(), i == s.port_index)) s.port_index = i;
        ImGui::EndCombo();
      }
      ImGui::SameLine();
      if (ImGui::Button("Connect")) {
        const std::string path = s.ports[std::clamp(s.port_index, 0, (int)s.ports.size() - 1)];
        s.reader = std::make_unique<hw::SerialReader>([path] { return hw::open_serial_port(path); });
        s.reader->start();
        s.source = LiveSource::kSerial;
        s.connect_error.clear();
      }
    }
    const bool can_sim = ws.plan.has_value();
    if (!can_sim) ImGui::BeginDisabled();
    if (ImGui::Button("Start the built-in simulator")) {
      auto device = hw::describe_device(*ws.plan);
      auto motion = device.ok() ? hw::Motion::from_samples(*ws.plan, *device)
                                : Result<hw::Motion>(Error{device.error()});
      if (!motion.ok()) {
        s.connect_error = motion.error();
      } else {
        s.simulator =
            std::make_shared<hw::DeviceSimulator>(*device, std::move(motion).value(), hw::FaultSpec{});
        auto sim = s.simulator;
        s.reader = std::make_unique<hw::SerialReader>([sim]() -> Result<std::unique_ptr<hw::SerialPort>> {
          return std::unique_ptr<hw::SerialPort>(new hw::SimulatedPort(sim));
        });
        s.reader->start();
        s.source = LiveSource::kSimulator;
        s.connect_error.clear();
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Virtual device")) s.source = LiveSource::kVirtual;
    if (!can_sim) {
      ImGui::EndDisabled();
      ImGui::TextDisabled("(reduce first: the simulator and the virtual device need a plan)");
    }
    if (!s.connect_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", s.connect_error.c_str());
    return;
  }
  const char* what = s.source == LiveSource::kVirtual     ? "virtual device (sliders)"
                     : s.source == LiveSource::kSimulator ? "built-in simulator (plan's sample poses)"
                                                          : "serial device";
  ImGui::Text("Source: %s", what);
  ImGui::SameLine();
  if (ImGui::Button("Disconnect")) disconnect(s);
}

void draw_parts(LivePanelState& s, Workspace& ws) {
  if (s.source == LiveSource::kVirtual || !s.state) return;
  const hw::DeviceState& st = *s.state;
  ImGui::Text("%s  %zu parts", st.connected ? "connected" : "not connected", st.parts.size());
  if (ImGui::BeginTable("parts", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("id");
    ImGui::TableSetupColumn("type");
    ImGui::TableSetupColumn("status");
    ImGui::TableSetupColumn("data/s");
    ImGui::TableSetupColumn("lost/crc");
    ImGui::TableHeadersRow();
    for (const hw::PartState& p : st.parts) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%08x", p.id);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(!p.type_known                          ? "?"
                             : p.type.part_kind == TG_PART_SPLITTER ? "splitter"
                                                                    : "joint");
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(p.attached ? (p.attach_count > 1 ? "re-plugged" : "attached") : "lost");
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", p.data_rate);
      ImGui::TableNextColumn();
      ImGui::Text("%llu/%llu", (unsigned long long)p.counters.lost,
                  (unsigned long long)p.counters.crc_errors);
    }
    ImGui::EndTable();
  }
  if (!ws.plan) return;
  if (s.binding.bound) {
    ImGui::TextColored(ImVec4(0.4f, 1, 0.4f, 1), "Bound: the device matches the plan");
  } else {
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "Not bound yet. Differences from the instructions:");
    for (const std::string& d : s.binding.differences) ImGui::BulletText("%s", d.c_str());
  }
  ImGui::TextWrapped("Hold the device straight, then press Calibrate.");
  if (ImGui::Button("Calibrate")) {
    std::vector<SensorReading> readings;
    for (const hw::PartState& p : st.parts)
      if (p.attached && p.has_angles) readings.push_back({p.id, p.angles});
    const Status c = calibrate_straight(ws.calibration, readings);
    s.message = c ? "calibrated " + std::to_string(readings.size()) + " joints (Save project keeps it)" : c.error();
  }
}

void draw_virtual_device(LivePanelState& s, Workspace& ws) {
  if (s.source != LiveSource::kVirtual || !ws.plan || !s.live) return;
  const Plan& plan = *ws.plan;
  ImGui::TextUnformatted("Virtual device: pose a joint part");
  s.selected_part = std::clamp(s.selected_part, 0, (int)plan.parts.size() - 1);
  if (ImGui::BeginCombo("part", plan.parts[s.selected_part].label.c_str())) {
    for (int i = 0; i < (int)plan.parts.size(); ++i)
      if (plan.parts[i].kind == PartKind::kJoint &&
          ImGui::Selectable(plan.parts[i].label.c_str(), i == s.selected_part))
        s.selected_part = i;
    ImGui::EndCombo();
  }
  if (plan.parts[s.selected_part].kind == PartKind::kJoint) {
    JointAngles& a = s.virtual_angles[s.selected_part];
    float deg[4] = {float(a.twist1 * 180 / std::numbers::pi), float(a.bend_a * 180 / std::numbers::pi), float(a.bend_b * 180 / std::numbers::pi),
                    float(a.twist2 * 180 / std::numbers::pi)};
    const char* names[4] = {"twist 1", "bend a", "bend b", "twist 2"};
    for (int k = 0; k < 4; ++k)
      ImGui::SliderFloat(names[k], &deg[k], k == 1 || k == 2 ? -120.f : -180.f,
                         k == 1 || k == 2 ? 120.f : 180.f, "%.1f deg");
    a = {deg[0] * std::numbers::pi / 180, deg[1] * std::numbers::pi / 180, deg[2] * std::numbers::pi / 180, deg[3] * std::numbers::pi / 180};
    if (ImGui::Button("Straighten part")) a = {};
  }
}

void draw_recording(LivePanelState& s, Workspace& ws) {
  if (!s.recorder) return;
  Recorder& rec = *s.recorder;
  if (!s.recovery_checked) {
    s.recovery_checked = true;
    if (!s.journal_path.empty() && std::filesystem::exists(s.journal_path)) {
      auto j = io::read_take_journal(s.journal_path);
      if (j.ok() && j->joint_count == rec.joint_count() && j->root_count == rec.root_count()) {
        rec.replay(j->events);
        rec.drain_events();
        s.message = "recovered " + std::to_string(rec.takes().size()) + " take(s) from " + s.journal_path;
      }
    }
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Root placement (the device senses only local rotations)");
  float tr[3] = {(float)s.root_placement.translation.x(), (float)s.root_placement.translation.y(),
                 (float)s.root_placement.translation.z()};
  if (ImGui::DragFloat3("position", tr, 0.01f))
    s.root_placement.translation = Eigen::Vector3d(tr[0], tr[1], tr[2]);
  if (ImGui::SliderFloat("turn", &s.root_yaw_degrees, -180, 180, "%.0f deg"))
    s.root_placement.rotation = Eigen::AngleAxisd(s.root_yaw_degrees * std::numbers::pi / 180, Eigen::Vector3d::UnitY());

  ImGui::Separator();
  const bool live_ok = s.live && s.source != LiveSource::kNone;
  if (!live_ok) ImGui::BeginDisabled();
  const Take* current = rec.recording() ? rec.find_take(rec.current_take()) : nullptr;
  if (!rec.recording()) {
    if (ImGui::Button("Record take")) {
      auto id = rec.begin_take("", TakeMode::kContinuous);
      if (id.ok()) {
        s.take_start = s.clock;
        s.selected_take = *id;
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Key (K)") ||
        (live_ok && ImGui::IsKeyPressed(75 /* GLFW_KEY_K */, false) && !ImGui::GetIO().WantTextInput)) {
      const Take* sel = rec.find_take(s.selected_take);
      // Keys go into the selected keyframe take, or a new one.
      if (!sel || sel->mode != TakeMode::kKeyframe) {
        auto id = rec.begin_take("", TakeMode::kKeyframe);
        if (id.ok()) s.selected_take = *id, s.keyframe_cursor = 0;
        rec.end_take();
      }
      TakeKey key;
      key.time = s.keyframe_cursor;
      key.rotations.resize(rec.joint_count());
      for (int j = 0; j < rec.joint_count(); ++j) key.rotations[j] = s.live->pose().local[j].rotation;
      for (int r : s.live->roots()) key.root_translations.push_back(s.live->pose().local[r].translation);
      const Status st = rec.insert_key(s.selected_take, std::move(key));
      s.message = st ? "key at " + std::to_string(s.keyframe_cursor) + " s" : st.error();
      if (st) s.keyframe_cursor += s.keyframe_step;
      flush_journal(s);
    }
  } else {
    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "REC %.1f s, %zu keys", current ? current->duration() : 0.0,
                       current ? current->keys.size() : size_t(0));
    ImGui::SameLine();
    if (ImGui::Button("Stop")) {
      rec.end_take();
      flush_journal(s);
    }
  }
  if (!live_ok) ImGui::EndDisabled();

  ImGui::TextUnformatted("Takes");
  for (const Take& t : rec.takes()) {
    char label[200];
    std::snprintf(label, sizeof label, "%s  (%s, %zu keys, %.1f s)##%d", t.name.c_str(),
                  t.mode == TakeMode::kKeyframe ? "keys" : "continuous", t.keys.size(), t.duration(), t.id);
    if (ImGui::Selectable(label, t.id == s.selected_take)) {
      s.selected_take = t.id;
      s.selected_key = -1;
      std::snprintf(s.rename_buffer, sizeof s.rename_buffer, "%s", t.name.c_str());
    }
  }
  const Take* sel = rec.find_take(s.selected_take);
  if (sel && !rec.recording()) {
    ImGui::InputText("name", s.rename_buffer, sizeof s.rename_buffer);
    ImGui::SameLine();
    if (ImGui::Button("Rename")) {
      const Status st = rec.rename_take(sel->id, s.rename_buffer);
      s.message = st ? "renamed" : st.error();
    }
    float t = (float)s.play_time;
    if (ImGui::SliderFloat("time", &t, 0.0f, (float)std::max(sel->duration(), 0.01), "%.2f s")) {
      s.play_time = t;
      s.playing = false;
    }
    ImGui::SameLine();
    if (ImGui::Button(s.playing ? "Pause" : "Play")) s.playing = !s.playing;
    // Nearest key to the cursor, for deletion.
    int nearest = -1;
    double best = 1e9;
    for (int k = 0; k < (int)sel->keys.size(); ++k)
      if (std::abs(sel->keys[k].time - s.play_time) < best)
        best = std::abs(sel->keys[k].time - s.play_time), nearest = k;
    if (nearest >= 0) {
      ImGui::Text("nearest key %d at %.2f s", nearest, sel->keys[nearest].time);
      ImGui::SameLine();
      if (ImGui::Button("Delete key")) {
        const Status st = rec.delete_key(sel->id, nearest);
        s.message = st ? "key deleted" : st.error();
      }
    }
    if (ImGui::Button("Delete take")) {
      (void)rec.delete_take(sel->id);
      s.selected_take = -1;
    }
  }
  ImGui::Separator();
  if (s.export_path[0] == 0 && ws.has_character()) {
    std::filesystem::path p(ws.rig().source_path.empty() ? "character.glb" : ws.rig().source_path);
    std::snprintf(s.export_path, sizeof s.export_path, "%s",
                  (p.parent_path() / (p.stem().string() + "-takes.glb")).string().c_str());
  }
  ImGui::InputText("export to", s.export_path, sizeof s.export_path);
  ImGui::SliderFloat("key reduction", &s.reduce_tolerance, 0.0f, 2.0f,
                     s.reduce_tolerance > 0 ? "%.2f deg" : "off");
  if (ImGui::Button("Export takes as glTF") && ws.has_character()) {
    io::AnimationExportOptions opt;
    opt.reduction_tolerance_degrees = s.reduce_tolerance;
    auto r = io::export_gltf_with_takes(ws.rig(), rec.takes(), s.export_path, opt);
    s.message = r.ok()
                    ? "exported " + std::to_string(r->animation_names.size()) + " take(s) to " + s.export_path
                    : r.error();
  }
  flush_journal(s);
}

}  // namespace

LivePanelState::LivePanelState() = default;
LivePanelState::~LivePanelState() {
  if (reader) reader->stop();
}

void draw_live_panel(LivePanelState& s, Workspace& ws) {
  rebuild_live(s, ws);
  if (!ws.has_character()) {
    ImGui::TextDisabled("Open a character first.");
    return;
  }
  draw_connect(s, ws);
  draw_parts(s, ws);
  draw_virtual_device(s, ws);
  if (!s.live_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", s.live_error.c_str());
  ImGui::Checkbox("Character follows the device", &s.drive_character);
  draw_recording(s, ws);
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
}

void update_live(LivePanelState& s, Workspace& ws, double dt) {
  s.clock += dt;
  rebuild_live(s, ws);
  if (!s.live || !ws.plan) return;
  if (s.reader) {
    s.state = s.reader->latest();
    if (s.state) {
      s.binding = bind_device(*ws.plan, physical_parts(*s.state));
      if (s.binding.bound) device_angles(*s.state, s.binding, *ws.plan, ws.calibration, s.angles);
    }
  } else if (s.source == LiveSource::kVirtual) {
    s.angles = s.virtual_angles;
  }
  const bool live_input = s.source == LiveSource::kVirtual || (s.reader && s.binding.bound);
  if (live_input) s.live->update_from_angles(s.angles, s.root_placement);

  Recorder* rec = s.recorder.get();
  if (rec && rec->recording() && live_input) {
    const double t = std::round((s.clock - s.take_start) / kDeviceFramePeriod) * kDeviceFramePeriod;
    (void)rec->add_key(t, s.live->pose(), s.live->roots());
    if (s.clock - s.last_journal_flush >= 0.25) {
      flush_journal(s);
      s.last_journal_flush = s.clock;
    }
  }
  // Playback of the selected take wins over live input when playing or scrubbed (not while recording).
  const Take* sel = rec ? rec->find_take(s.selected_take) : nullptr;
  if (sel && !rec->recording() && !sel->keys.empty() && (s.playing || !live_input)) {
    if (s.playing) {
      s.play_time += dt;
      if (s.play_time > sel->duration()) s.play_time = 0;
    }
    std::vector<Eigen::Quaterniond> rot;
    std::vector<Eigen::Vector3d> tr;
    sample_take(*sel, s.play_time, rot, tr);
    Pose p = s.live->pose();
    for (size_t j = 0; j < rot.size() && j < p.local.size(); ++j) p.local[j].rotation = rot[j];
    for (size_t r = 0; r < tr.size(); ++r) p.local[s.live->roots()[r]].translation = tr[r];
    (void)ws.scene().set_pose(p);
    return;
  }
  if (live_input && s.drive_character) (void)ws.scene().set_pose(s.live->pose());
}

}  // namespace tangible::app
