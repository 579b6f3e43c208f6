#include "app/gui/live_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "app/live_session.h"
#include "app/part_names.h"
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

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

void disconnect(LivePanelState& s) {
  if (s.reader) s.reader->stop();
  s.reader.reset();
  s.simulator.reset();
  s.state.reset();
  s.source = LiveSource::kNone;
}

Status ensure_journal(LivePanelState& s) {
  if (s.journal || s.journal_path.empty() || !s.recorder) return {};
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(s.journal_path).parent_path(), ec);
  auto w = io::TakeJournalWriter::create(s.journal_path, s.recorder->joint_count(), s.recorder->root_count(),
                                         s.recorder->snapshot());
  if (!w.ok()) return Error{w.error()};
  s.journal = std::make_unique<io::TakeJournalWriter>(std::move(w.value()));
  s.recorder->drain_events();  // the snapshot holds them
  return {};
}

// Hands the recorder's pending events to the journal (edits outside a live take: keys, renames).
void flush_journal(LivePanelState& s) {
  if (!s.recorder || !s.recorder->has_pending_events()) return;
  if (Status st = ensure_journal(s); !st) {
    s.message = st.error();
    return;
  }
  if (s.journal)
    if (Status st = s.journal->append(s.recorder->drain_events()); !st) s.message = st.error();
}

// The takes a crashed session left in this character's journal (once per character).
void recover_journal_takes(LivePanelState& s) {
  if (s.recovery_checked || !s.recorder) return;
  s.recovery_checked = true;
  if (s.journal_path.empty() || !std::filesystem::exists(s.journal_path)) return;
  auto j = io::read_take_journal(s.journal_path);
  if (!j.ok()) {
    s.message = j.error();
    return;
  }
  if (j->joint_count != s.recorder->joint_count() || j->root_count != s.recorder->root_count()) return;
  s.recorder->replay(j->events);
  s.recorder->drain_events();
  if (!s.recorder->takes().empty())
    s.message = "recovered " + std::to_string(s.recorder->takes().size()) + " take(s) from " + s.journal_path;
}

// A new character resets the tab: connection, takes, journal, export path and messages are that
// character's. A new plan for the same character rebuilds the session only (the takes stay).
void rebuild_live(LivePanelState& s, Workspace& ws) {
  std::shared_ptr<const Rig> rig_ptr = ws.has_character() ? ws.rig_ptr() : nullptr;
  const Rig* rig = rig_ptr.get();
  const Plan* plan = ws.plan ? &*ws.plan : nullptr;
  const size_t parts = plan ? plan->parts.size() : 0;
  std::vector<int> signature;  // what the session depends on: the parts' kinds and joints
  if (plan)
    for (const PlanPart& p : plan->parts)
      signature.push_back(p.kind == PartKind::kJoint ? p.joint : -2 - p.parent);
  if (rig_ptr == s.built_rig && plan == s.built_plan && signature == s.built_plan_signature) return;
  const bool new_character = rig_ptr != s.built_rig;
  s.built_rig = rig_ptr;  // held: a new character never has the old one's address
  s.built_plan = plan;
  s.built_plan_signature = std::move(signature);
  s.session.reset();
  s.live_error.clear();
  if (new_character || !plan) {
    disconnect(s);
    s.connect_error.clear();
  }
  if (new_character) {
    s.recorder.reset();
    s.journal.reset();
    s.recovery_checked = false;
    s.export_path[0] = 0;
    s.message.clear();
    s.selected_take = -1;
    s.playing = false;
    s.play_time = 0;
    s.exported.clear();
    s.selected_part = -1;
    if (!rig) return;
    s.recorder = std::make_unique<Recorder>(Recorder::for_skeleton(rig->skeleton));
    const std::filesystem::path folder = ws.output_folder();
    const std::string stem =
        std::filesystem::path(rig->source_path.empty() ? "character" : rig->source_path).stem().string();
    s.journal_path = (folder / (stem + ".takes.journal")).string();
    std::snprintf(s.export_path, sizeof s.export_path, "%s",
                  (folder / (stem + "-takes.glb")).string().c_str());
    recover_journal_takes(s);
  }
  if (!rig || !plan) return;
  auto session = LiveSession::create(*rig, *plan, *s.recorder, live_session_options());
  if (!session.ok()) {
    s.live_error = session.error();
    return;
  }
  s.session = std::move(session).value();
  s.session->journal_sink = [&s](std::vector<RecorderEvent> events) -> Status {
    if (Status st = ensure_journal(s); !st) return st;
    return s.journal ? s.journal->append(events) : Status{};
  };
  s.virtual_angles.assign(parts, JointAngles{});
  // The virtual device starts in the plan's bind-pose angles.
  for (size_t i = 0; i < parts; ++i)
    if (plan->parts[i].kind == PartKind::kJoint)
      s.virtual_angles[i] = joint_angles_from_rotation(plan->parts[i].rest_rotation);
}

double device_clock(const LivePanelState& s) { return s.reader ? s.reader->clock() : s.clock; }

void draw_connect(LivePanelState& s, Workspace& ws) {
  ImGui::TextUnformatted("Device");
  if (s.source == LiveSource::kNone) {
    if (ImGui::Button("List serial ports")) {
      s.ports.clear();
      s.connect_error.clear();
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
    const bool can_sim = ws.plan.has_value() && s.session;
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
  ImGui::TextWrapped("Source: %s", what);
  if (ImGui::Button("Disconnect")) disconnect(s);
}

// "J2 · wing_upper_L" for a bound part id, "" when the id is not bound.
std::string bound_part_name(const LivePanelState& s, const Workspace& ws, uint32_t id) {
  if (!s.session || !ws.plan || !ws.has_character()) return std::string();
  const std::vector<uint32_t>& ids = s.session->binding().part_ids;
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id && id != 0) return part_display_name(*ws.plan, static_cast<int>(i), &ws.rig().skeleton);
  return std::string();
}

void draw_link_quality(const LivePanelState& s) {
  if (!s.session || !s.session->bound()) return;
  const LinkQuality& q = s.session->link_quality();
  const double received = 100.0 * q.received_fraction();
  const ImVec4 colour = received >= 99.0   ? ImVec4(0.4f, 1, 0.4f, 1)
                        : received >= 95.0 ? ImVec4(1, 0.8f, 0.3f, 1)
                                           : ImVec4(1, 0.4f, 0.3f, 1);
  ImGui::TextColored(colour, "Link: %.1f%% of samples received, longest silence %.0f ms", received,
                     1000.0 * q.worst_silence);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Samples of the bound joint parts that arrived, out of those their 50 Hz rate promises.\n"
        "Good: above 99%%. Short losses (up to 100 ms) are bridged by interpolation between genuine\n"
        "samples; longer silences are marked as gaps in the take (red on its timeline).");
}

void draw_parts(LivePanelState& s, Workspace& ws) {
  if (s.source == LiveSource::kVirtual || !s.state) return;
  const hw::DeviceState& st = *s.state;
  ImGui::Text("%s  %zu parts", st.connected ? "connected" : "not connected", st.parts.size());
  draw_link_quality(s);
  if (ImGui::BeginTable("parts", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("part");
    ImGui::TableSetupColumn("type");
    ImGui::TableSetupColumn("status");
    ImGui::TableSetupColumn("data/s");
    ImGui::TableSetupColumn("lost/crc");
    ImGui::TableHeadersRow();
    for (const hw::PartState& p : st.parts) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const std::string name = bound_part_name(s, ws, p.id);
      if (name.empty())
        ImGui::Text("%08x", p.id);
      else
        ImGui::Text("%s (%08x)", name.c_str(), p.id);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(!p.type_known                          ? "?"
                             : p.type.part_kind == TG_PART_SPLITTER ? "splitter"
                                                                    : "joint");
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(p.attached ? (p.attach_count > 1 ? "re-plugged" : "attached") : "lost");
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", p.data_rate);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("angle messages per second over the last second (joints: 50)");
      ImGui::TableNextColumn();
      ImGui::Text("%llu/%llu", (unsigned long long)p.counters.lost,
                  (unsigned long long)p.counters.crc_errors);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "lost: messages of this part missing by sequence-number gap (or replaced by newer ones in a "
            "relay)\n"
            "crc: damaged frames that named this part. A few per minute are harmless.");
    }
    ImGui::EndTable();
  }
  if (!ws.plan || !s.session) return;
  const DeviceBinding& b = s.session->binding();
  if (b.bound) {
    ImGui::TextColored(ImVec4(0.4f, 1, 0.4f, 1), "Bound: the device matches the plan");
    if (ImGui::TreeNode("Binding")) {
      for (size_t i = 0; i < b.part_ids.size(); ++i)
        if (b.part_ids[i] != 0)
          ImGui::BulletText("%s: part %08x", part_display_name(*ws.plan, (int)i, &ws.rig().skeleton).c_str(),
                            b.part_ids[i]);
      ImGui::TreePop();
    }
  } else {
    ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "Not bound yet. Differences from the instructions:");
    for (const std::string& d : b.differences) ImGui::BulletText("%s", d.c_str());
  }
  ImGui::TextWrapped("Hold the device straight, then press Calibrate.");
  if (ImGui::Button("Calibrate")) {
    std::vector<SensorReading> readings;
    for (const hw::PartState& p : st.parts)
      if (p.attached && p.has_angles) readings.push_back({p.id, p.angles});
    const Status c = calibrate_straight(ws.calibration, readings);
    s.message =
        c ? "calibrated " + std::to_string(readings.size()) + " joints (Save project keeps it)" : c.error();
  }
}

void draw_virtual_device(LivePanelState& s, Workspace& ws) {
  if (s.source != LiveSource::kVirtual || !ws.plan || !s.session) return;
  const Plan& plan = *ws.plan;
  if (plan.parts.empty()) return;
  const Skeleton* skeleton = &ws.rig().skeleton;
  ImGui::TextUnformatted("Virtual device: pose a joint part");
  if (s.selected_part < 0 || s.selected_part >= (int)plan.parts.size() ||
      plan.parts[s.selected_part].kind != PartKind::kJoint)
    s.selected_part = first_joint_part(plan);
  if (ImGui::BeginCombo("part", part_display_name(plan, s.selected_part, skeleton).c_str())) {
    for (int i = 0; i < (int)plan.parts.size(); ++i)
      if (plan.parts[i].kind == PartKind::kJoint &&
          ImGui::Selectable(part_display_name(plan, i, skeleton).c_str(), i == s.selected_part))
        s.selected_part = i;
    ImGui::EndCombo();
  }
  if (plan.parts[s.selected_part].kind == PartKind::kJoint) {
    JointAngles& a = s.virtual_angles[s.selected_part];
    float deg[4] = {float(a.twist1 / kRadiansPerDegree), float(a.bend_a / kRadiansPerDegree),
                    float(a.bend_b / kRadiansPerDegree), float(a.twist2 / kRadiansPerDegree)};
    const char* names[4] = {"twist 1", "bend a", "bend b", "twist 2"};
    for (int k = 0; k < 4; ++k)
      ImGui::SliderFloat(names[k], &deg[k], k == 1 || k == 2 ? -120.f : -180.f,
                         k == 1 || k == 2 ? 120.f : 180.f, "%.1f deg");
    a = {deg[0] * kRadiansPerDegree, deg[1] * kRadiansPerDegree, deg[2] * kRadiansPerDegree,
         deg[3] * kRadiansPerDegree};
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
    placement.rotation = Eigen::AngleAxisd(s.root_yaw_degrees * kRadiansPerDegree, Eigen::Vector3d::UnitY());
    s.session->set_root_placement(placement);
  }
}

// Record take / Key / Stop.
void draw_record_buttons(LivePanelState& s, Workspace& ws) {
  Recorder& rec = *s.recorder;
  const Take* current = rec.recording() ? rec.find_take(rec.current_take()) : nullptr;
  if (rec.recording()) {
    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "REC %.1f s, %zu keys", current ? current->duration() : 0.0,
                       current ? current->keys.size() : size_t(0));
    ImGui::SameLine();
    if (ImGui::Button("Stop")) {
      if (s.session) {
        const Status st = s.session->end_take(s.source == LiveSource::kVirtual ? s.clock : device_clock(s));
        if (!st) s.message = st.error();
      } else {
        rec.end_take();
      }
      flush_journal(s);
    }
    return;
  }
  const std::string why = record_blocked_reason(s, ws);
  if (!why.empty()) ImGui::BeginDisabled();
  if (ImGui::Button("Record take")) {
    const bool virtual_device = s.source == LiveSource::kVirtual;
    auto id = s.session->begin_take("", virtual_device ? s.clock : device_clock(s), virtual_device);
    if (id.ok())
      s.selected_take = *id, s.playing = false;
    else
      s.message = id.error();
  }
  ImGui::SameLine();
  if (ImGui::Button("Key (K)") ||
      (why.empty() && ImGui::IsKeyPressed(75 /* GLFW_KEY_K */, false) && !ImGui::GetIO().WantTextInput)) {
    const Take* sel = rec.find_take(s.selected_take);
    // Keys go into the selected keyframe take, or a new one.
    if (!sel || sel->mode != TakeMode::kKeyframe) {
      auto id = rec.begin_take("", TakeMode::kKeyframe);
      if (id.ok()) s.selected_take = *id, s.keyframe_cursor = 0;
      rec.end_take();
    }
    const LivePose& live = s.session->live();
    TakeKey key;
    key.time = s.keyframe_cursor;
    key.rotations.resize(rec.joint_count());
    for (int j = 0; j < rec.joint_count(); ++j) key.rotations[j] = live.pose().local[j].rotation;
    for (int r : live.roots()) key.root_translations.push_back(live.pose().local[r].translation);
    const Status st = rec.insert_key(s.selected_take, std::move(key));
    char text[64];
    std::snprintf(text, sizeof text, "key at %.2f s", s.keyframe_cursor);
    s.message = st ? text : st.error();
    if (st) s.keyframe_cursor += s.keyframe_step;
    flush_journal(s);
  }
  if (!why.empty()) {
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::TextDisabled("(%s)", why.c_str());
  }
}

// The take's time slider with its gaps drawn over it in red.
void draw_take_timeline(LivePanelState& s, const Take& take) {
  float t = (float)s.play_time;
  const float duration = (float)std::max(take.duration(), 0.01);
  if (ImGui::SliderFloat("time", &t, 0.0f, duration, "%.2f s")) {
    s.play_time = t;
    s.playing = false;
  }
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  const float width = ImGui::CalcItemWidth();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (const TakeGap& g : take.gaps) {
    const float a = lo.x + width * std::clamp((float)g.start / duration, 0.0f, 1.0f);
    const float b = lo.x + width * std::clamp((float)g.end / duration, 0.0f, 1.0f);
    draw->AddRectFilled(ImVec2(a, hi.y - 4), ImVec2(std::max(b, a + 2), hi.y), IM_COL32(230, 60, 50, 255));
  }
  if (!take.gaps.empty()) {
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%zu gap(s) without device samples longer than 100 ms",
                       take.gaps.size());
    if (ImGui::IsItemHovered()) {
      std::string tip;
      for (const TakeGap& g : take.gaps) {
        char line[96];
        std::snprintf(line, sizeof line, "%.2f-%.2f s:", g.start, g.end);
        tip += line;
        for (const std::string& p : g.parts) tip += " " + p;
        tip += "\n";
      }
      ImGui::SetTooltip("%s", tip.c_str());
    }
  }
  ImGui::SameLine();
  if (ImGui::Button(s.playing ? "Pause" : "Play")) s.playing = !s.playing;
}

void draw_take_list(LivePanelState& s) {
  Recorder& rec = *s.recorder;
  ImGui::TextUnformatted("Takes");
  for (const Take& t : rec.takes()) {
    char label[200];
    std::snprintf(label, sizeof label, "%s  (%s, %zu keys, %.1f s)##%d", t.name.c_str(),
                  t.mode == TakeMode::kKeyframe ? "keys" : "continuous", t.keys.size(), t.duration(), t.id);
    if (ImGui::Selectable(label, t.id == s.selected_take)) {
      s.selected_take = t.id;
      std::snprintf(s.rename_buffer, sizeof s.rename_buffer, "%s", t.name.c_str());
    }
  }
  const Take* sel = rec.find_take(s.selected_take);
  if (!sel || rec.recording()) return;
  ImGui::InputText("name", s.rename_buffer, sizeof s.rename_buffer);
  ImGui::SameLine();
  if (ImGui::Button("Rename")) {
    const Status st = rec.rename_take(sel->id, s.rename_buffer);
    s.message = st ? "renamed" : st.error();
  }
  draw_take_timeline(s, *sel);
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

void draw_export(LivePanelState& s, Workspace& ws) {
  ImGui::Separator();
  ImGui::InputText("export to", s.export_path, sizeof s.export_path);
  ImGui::SliderFloat("key reduction", &s.reduce_tolerance, 0.0f, 2.0f,
                     s.reduce_tolerance > 0 ? "%.2f deg" : "off: every key");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Keys that linear interpolation between the kept keys reproduces within this many degrees are\n"
        "dropped (default %.2f: the driven bones stay within 0.5 degrees of the plan). 0 keeps every key.",
        kDefaultKeyToleranceDegrees);
  if (ImGui::Button("Export takes as glTF") && ws.has_character()) {
    std::string message;
    export_all_takes(s, ws, &message);
    s.message = message;
  }
}

void draw_recording(LivePanelState& s, Workspace& ws) {
  if (!s.recorder) return;
  draw_root_placement(s);
  ImGui::Separator();
  draw_record_buttons(s, ws);
  draw_take_list(s);
  draw_export(s, ws);
  flush_journal(s);
}

}  // namespace

LivePanelState::LivePanelState() = default;
LivePanelState::~LivePanelState() {
  if (reader) reader->stop();
}

std::string record_blocked_reason(const LivePanelState& s, const Workspace& ws) {
  if (!ws.has_character()) return "Open a character first";
  if (!ws.plan) return "Reduce first";
  if (!s.session) return s.live_error.empty() ? "Reduce first" : "The plan does not fit this character";
  if (s.source == LiveSource::kNone) return "Connect or start the simulator";
  if (std::none_of(ws.plan->parts.begin(), ws.plan->parts.end(),
                   [](const PlanPart& p) { return p.kind == PartKind::kJoint; }))
    return "The plan has no joint parts";
  if (s.source != LiveSource::kVirtual && !s.session->bound()) return "Device not bound yet";
  return std::string();
}

int unexported_take_count(const LivePanelState& s) {
  if (!s.recorder) return 0;
  int n = 0;
  for (const Take& t : s.recorder->takes()) {
    auto it = s.exported.find(t.id);
    n += it == s.exported.end() || it->second != t.keys.size();
  }
  return n;
}

bool export_all_takes(LivePanelState& s, Workspace& ws, std::string* message) {
  if (!ws.has_character() || !s.recorder) {
    *message = "no character open: nothing to export";
    return false;
  }
  std::vector<Take> takes;
  std::string skipped;
  for (const Take& t : s.recorder->takes()) {
    if (t.keys.empty())
      skipped += (skipped.empty() ? "" : ", ") + ("'" + t.name + "'");
    else if (s.recorder->recording() && t.id == s.recorder->current_take())
      skipped += (skipped.empty() ? "" : ", ") + ("'" + t.name + "' (still recording)");
    else
      takes.push_back(t);
  }
  if (takes.empty()) {
    *message = skipped.empty() ? "no takes to export" : "nothing exported: no keys in " + skipped;
    return false;
  }
  io::AnimationExportOptions opt;
  opt.reduction_tolerance_degrees = s.reduce_tolerance;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(s.export_path).parent_path(), ec);
  auto r = io::export_gltf_with_takes(ws.rig(), takes, s.export_path, opt);
  if (!r.ok()) {
    *message = r.error();
    return false;
  }
  for (const Take& t : takes) s.exported[t.id] = t.keys.size();
  char text[160];
  std::snprintf(text, sizeof text, "exported %zu take(s), %lld of %lld keys", takes.size(), r->keys_written,
                r->keys_recorded);
  *message = std::string(text) + " to " + s.export_path;
  if (!skipped.empty()) *message += "; not exported (no keys): " + skipped;
  return true;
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
  if (s.session) {
    ImGui::TextWrapped("Bones without a joint: %s", s.session->live().fill_description().c_str());
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Filled from the sample poses by pose-space interpolation. 'auto' chose this\n"
                        "configuration for this character by leave-one-out over its samples; the error\n"
                        "is how far a held-out sample pose is missed (lower is better; under 1%% is good).");
  }
  ImGui::Checkbox("Character follows the device", &s.drive_character);
  if (s.live_drives) ImGui::TextWrapped("The device drives the character: the clip player is paused.");
  draw_recording(s, ws);
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
}

void update_live(LivePanelState& s, Workspace& ws, double dt) {
  s.clock += dt;
  rebuild_live(s, ws);
  s.live_drives = false;
  ws.live_drives_pose = false;
  if (!s.session || !ws.plan) return;
  LiveSession& session = *s.session;
  bool live_input = false;
  if (s.reader) {
    s.state = s.reader->latest();
    if (s.state && s.state->version != s.stepped_version) {
      s.stepped_version = s.state->version;
      session.step(device_frame(*s.state), ws.calibration);
    }
    live_input = session.bound();
  } else if (s.source == LiveSource::kVirtual) {
    session.step_virtual(s.clock, s.virtual_angles);
    live_input = true;
  }
  if (!session.last_error().empty()) s.message = session.last_error();

  // Playback of the selected take wins over live input when playing or scrubbed (not while recording).
  Recorder& rec = *s.recorder;
  const Take* sel = rec.find_take(s.selected_take);
  if (sel && !rec.recording() && !sel->keys.empty() && (s.playing || !live_input)) {
    if (s.playing) {
      s.play_time += dt;
      if (s.play_time > sel->duration()) s.play_time = 0;
    }
    std::vector<Eigen::Quaterniond> rot;
    std::vector<Eigen::Vector3d> tr;
    sample_take(*sel, s.play_time, rot, tr);
    Pose p = session.live().pose();
    for (size_t j = 0; j < rot.size() && j < p.local.size(); ++j) p.local[j].rotation = rot[j];
    for (size_t r = 0; r < tr.size(); ++r) p.local[session.live().roots()[r]].translation = tr[r];
    (void)ws.scene().set_pose(p);
    return;
  }
  if (live_input && s.drive_character) {
    // The live pose's one forward-kinematics and skinning pass feeds the renderer directly.
    s.live_drives = true;
    ws.playback.playing = false;
    ws.live_drives_pose = true;
    (void)ws.scene().set_skinned_pose(session.live().world(), session.live().skinning());
  }
}

}  // namespace tangible::app
