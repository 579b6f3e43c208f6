#include "app/gui/live_panel.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/gui/layout_check.h"
#include "app/gui/live_calibration.h"
#include "app/gui/live_link_line.h"
#include "app/gui/live_takes.h"
#include "app/gui/live_widgets.h"
#include "app/gui/ui_script.h"
#include "app/live_host.h"
#include "app/part_names.h"
#include "hw/device_description.h"
#include "hw/device_simulator.h"
#include "hw/motion.h"
#include "hw/serial_port.h"
#include "hw/serial_reader.h"
#include "hw/simulated_port.h"
#include "io/take_journal.h"

namespace tangible::app {

namespace {

// What the parts table's columns mean (header and cell tooltips say the same).
constexpr const char* kPartTip =
    "The part's id as the device reports it. Once the device is bound, its name in the plan and the\n"
    "instructions comes first (J: a joint part, S: a splitter); before that, its type (joint,\n"
    "splitter, or ? while it has not said).";
constexpr const char* kStatusTip =
    "attached: heard from within the last 2 s.\n"
    "lost: silent for 2 s (unplugged, or the link to it broke); the parts plugged into it go with it.\n"
    "re-plugged: attached again after it was lost (check that it went back into the same outlet).";
constexpr const char* kRateTip =
    "Angle messages per second over the last second. Good: 50 for a joint; splitters send none (0).";
constexpr const char* kLostCrcTip =
    "lost: messages of this part missing by a gap in their sequence numbers (or replaced by newer ones\n"
    "queued in a relay).\n"
    "crc: damaged frames that named this part, rejected by their checksum.\n"
    "Good: both stay near 0. A few per minute are harmless; counts that keep rising mean a loose plug or\n"
    "a bad cable.";
constexpr const char* kFillTip =
    "The bones no joint part drives are filled from the sample poses by pose-space\n"
    "interpolation. 'auto' chose this configuration for this character by leave-one-out\n"
    "over its samples; the error is how far a held-out sample pose is missed, as a share of\n"
    "the character's bind-pose diagonal (lower is better; under 1% is good).";

const char* source_word(LiveSource s) {
  switch (s) {
    case LiveSource::kNone:
      return "none";
    case LiveSource::kVirtual:
      return "virtual";
    case LiveSource::kSimulator:
      return "simulator";
    case LiveSource::kSerial:
      return "serial";
  }
  return "none";
}

void disconnect(LivePanelState& s) {
  if (s.reader) s.reader->stop();
  s.reader.reset();
  s.simulator.reset();
  s.state.reset();
  s.source = LiveSource::kNone;
}

// The plan the live session runs on: the workspace's, or for a character with only blend shapes (no skin,
// nothing to reduce) the empty plan whose joint parts are all free joints; null before a reduction.
const Plan* live_plan(const LivePanelState& s, const Workspace& ws) {
  if (ws.plan) return &*ws.plan;
  return ws.has_character() && morph_only(ws.rig()) ? &s.blend_shapes_plan : nullptr;
}

// A new character resets the tab: connection, takes, journal, export path and messages are that
// character's. A new plan for the same character rebuilds the session only (the takes stay).
void rebuild_live(LivePanelState& s, Workspace& ws) {
  std::shared_ptr<const Rig> rig_ptr = ws.has_character() ? ws.rig_ptr() : nullptr;
  const Rig* rig = rig_ptr.get();
  const Plan* plan = live_plan(s, ws);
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
    s.doc = ws.doc();
    s.message.clear();
    s.selected_take = -1;
    s.playing = false;
    s.play_time = 0;
    s.selected_part = -1;
    s.export_path[0] = 0;
    if (s.doc) std::snprintf(s.export_path, sizeof s.export_path, "%s", s.doc->export_path.c_str());
    if (!rig) return;
  }
  if (!rig || !plan) return;
  auto session = LiveSession::create(*rig, *plan, *s.recorder(), live_session_options());
  if (!session.ok()) {
    s.live_error = session.error();
    return;
  }
  s.session = std::move(session).value();
  // A character with blend shapes: joints plugged beside the plan are free joints for the mapping.
  s.session->set_accept_free_joints(rig->mesh.morph_channel_count() > 0);
  TakeLedger* ledger = &s.doc->takes;
  s.session->journal_sink = [ledger](std::vector<RecorderEvent> events) -> Status {
    return ledger->append(events);
  };
  s.virtual_angles.assign(parts, JointAngles{});
  // The virtual device starts in the plan's bind-pose angles.
  for (size_t i = 0; i < parts; ++i)
    if (plan->parts[i].kind == PartKind::kJoint)
      s.virtual_angles[i] = joint_angles_from_rotation(plan->parts[i].rest_rotation);
}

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
        const int baud = serial_link_baud(live_plan(s, ws));  // the plan's kit's link
        s.reader =
            std::make_unique<hw::SerialReader>([path, baud] { return hw::open_serial_port(path, baud); });
        s.reader->start();
        s.source = LiveSource::kSerial;
        s.connect_error.clear();
      }
    }
    const Plan* sim_plan = live_plan(s, ws);
    const bool can_sim = sim_plan && s.session;
    if (!can_sim) ImGui::BeginDisabled();
    if (ImGui::Button("Start the built-in simulator")) {
      auto device = hw::describe_device(*sim_plan);
      // With blend shapes to drive, one free joint (F1) beside the plan, cycling through the expressions.
      if (device.ok() && ws.has_character() && ws.rig().mesh.morph_channel_count() > 0)
        if (Status st = hw::add_free_joints(*device, 1); !st) device = Error{st.error()};
      auto motion = device.ok() ? hw::Motion::from_samples(*sim_plan, *device)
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
      text_wrapped_disabled("(reduce first: the simulator and the virtual device need a plan)");
    }
    if (!s.connect_error.empty()) text_wrapped_coloured(ImVec4(1, 0.4f, 0.3f, 1), s.connect_error);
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
  const Plan* plan = live_plan(s, ws);
  if (!s.session || !plan || !ws.has_character()) return std::string();
  const std::vector<uint32_t>& ids = s.session->binding().part_ids;
  for (size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id && id != 0) return part_display_name(*plan, static_cast<int>(i), &ws.rig().skeleton);
  const std::vector<uint32_t>& free = s.session->binding().free_joints;
  for (size_t f = 0; f < free.size(); ++f)
    if (free[f] == id && id != 0) return "free joint " + std::to_string(f + 1) + " (blend shapes)";
  return std::string();
}

void draw_parts(LivePanelState& s, Workspace& ws) {
  if (s.source == LiveSource::kVirtual || !s.state) return;
  const hw::DeviceState& st = *s.state;
  ImGui::Text("%s  %zu parts", st.connected ? "connected" : "not connected", st.parts.size());
  draw_link_quality(s);
  // Four columns that fit the side panel at 1280x800: the part (its plan name and id, wrapped in the
  // stretching column), then three narrow fixed ones. The part's type is in its name (J/S) once bound,
  // before that in front of the id.
  std::vector<std::string> rows;  // the part cells as shown, for a running script
  if (ImGui::BeginTable("parts", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("status");
    ImGui::TableSetupColumn("data/s");
    ImGui::TableSetupColumn("lost/crc");
    // The header row by hand, so that each header explains its column.
    const char* tips[4] = {kPartTip, kStatusTip, kRateTip, kLostCrcTip};
    ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
    for (int c = 0; c < 4; ++c) {
      ImGui::TableSetColumnIndex(c);
      ImGui::TableHeader(ImGui::TableGetColumnName(c));
      item_tooltip(tips[c]);
    }
    for (const hw::PartState& p : st.parts) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const std::string name = bound_part_name(s, ws, p.id);
      char id[16];
      std::snprintf(id, sizeof id, "%08x", p.id);
      const char* type = !p.type_known ? "?" : p.type.part_kind == TG_PART_SPLITTER ? "splitter" : "joint";
      rows.push_back(name.empty() ? std::string(type) + " " + id : name + " (" + id + ")");
      ImGui::TextWrapped("%s", rows.back().c_str());
      item_tooltip(kPartTip);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(p.attached ? (p.attach_count > 1 ? "re-plugged" : "attached") : "lost");
      item_tooltip(kStatusTip);
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", p.data_rate);
      item_tooltip(kRateTip);
      ImGui::TableNextColumn();
      ImGui::Text("%llu/%llu", (unsigned long long)p.counters.lost,
                  (unsigned long long)p.counters.crc_errors);
      item_tooltip(kLostCrcTip);
    }
    layout_check_table("Live/parts");
    ImGui::EndTable();
  }
  if (ScriptRegistry& r = script_registry(); r.active()) {
    std::string joined;
    for (const std::string& row : rows) {
      if (!joined.empty()) joined += '\n';
      joined += row;
    }
    r.publish("live.parts", joined);
  }
  const Plan* plan = live_plan(s, ws);
  if (!plan || !s.session) return;
  const DeviceBinding& b = s.session->binding();
  if (b.bound) {
    ImGui::TextColored(ImVec4(0.4f, 1, 0.4f, 1), plan->parts.empty()
                                                     ? "Bound: every joint part is a free joint"
                                                     : "Bound: the device matches the plan");
    if (ImGui::TreeNode("Binding")) {
      for (size_t i = 0; i < b.part_ids.size(); ++i)
        if (b.part_ids[i] != 0)
          ImGui::BulletText("%s: part %08x", part_display_name(*plan, (int)i, &ws.rig().skeleton).c_str(),
                            b.part_ids[i]);
      for (size_t f = 0; f < b.free_joints.size(); ++f)
        ImGui::BulletText("free joint %zu (blend shapes): part %08x", f + 1, b.free_joints[f]);
      ImGui::TreePop();
    }
  } else {
    text_wrapped_coloured(ImVec4(1, 0.7f, 0.3f, 1), "Not bound yet. Differences from the instructions:");
    for (const std::string& d : b.differences) {
      ImGui::Bullet();
      ImGui::TextWrapped("%s", d.c_str());
    }
  }
  draw_calibration(s, ws, st);
}

void draw_recording(LivePanelState& s, Workspace& ws) {
  if (!s.recorder()) return;
  draw_root_placement(s);
  ImGui::Separator();
  draw_takes(s, ws);
}

// The takes and the last message are at the panel's foot, below the device's parts when one is connected:
// when the message changes (it goes on the status line too, the newest there) or the panel's contents do (a
// device connected or bound, a take recorded, selected or exported), the panel scrolls to its foot, so that
// the selected take's Play and the message are in view. Call after the panel's last item.
void keep_news_in_view(LivePanelState& s, Workspace& ws) {
  const Recorder* rec = s.recorder();
  const std::string layout =
      std::string(source_word(s.source)) + (s.session && s.session->bound() ? " bound" : "") + " take " +
      std::to_string(s.selected_take) + " of " + std::to_string(rec ? rec->takes().size() : 0) +
      (rec && rec->recording() ? " rec" : "");
  bool news = false;
  if (s.message != s.shown_message) {
    s.shown_message = s.message;
    if (!s.message.empty()) ws.status_line = s.message, news = true;
  }
  if (layout != s.shown_layout) {
    news = news || (rec && rec->find_take(s.selected_take));
    s.shown_layout = layout;
  }
  // Also while the panel's height still changes after the news (the parts table and the binding fill in
  // over the frames after a device connects), unless the user scrolls or clicks meanwhile.
  const float height = ImGui::GetCursorPosY();
  if (news)
    s.follow_frames = 3;
  else if (s.follow_frames > 0 && height != s.shown_height)
    s.follow_frames = 3;
  s.shown_height = height;
  const ImGuiIO& io = ImGui::GetIO();
  if (io.MouseWheel != 0.0f || ImGui::IsMouseClicked(0)) s.follow_frames = 0;
  if (s.follow_frames > 0) {
    --s.follow_frames;
    ImGui::SetScrollHereY(1.0f);
  }
}

}  // namespace

LivePanelState::LivePanelState() = default;
LivePanelState::~LivePanelState() {
  if (reader) reader->stop();
}

std::string record_blocked_reason(const LivePanelState& s, const Workspace& ws) {
  if (!ws.has_character()) return "Open a character first";
  const Plan* plan = live_plan(s, ws);
  if (!plan) return "Reduce first";
  if (!s.session) return s.live_error.empty() ? "Reduce first" : "The plan does not fit this character";
  if (s.source == LiveSource::kNone) return "Connect or start the simulator";
  if (std::none_of(plan->parts.begin(), plan->parts.end(),
                   [](const PlanPart& p) { return p.kind == PartKind::kJoint; }) &&
      s.session->binding().free_joints.empty())
    return plan->parts.empty() ? "Plug in a joint for the blend shapes" : "The plan has no joint parts";
  if (s.source != LiveSource::kVirtual && !s.session->bound()) return "Device not bound yet";
  return std::string();
}

void draw_live_panel(LivePanelState& s, Workspace& ws) {
  rebuild_live(s, ws);
  // What a running script reads while the tab shows (live.*) is refreshed every frame, so that a value a
  // widget no longer shows (the part box once disconnected, a tooltip no longer hovered) disappears.
  ScriptRegistry& r = script_registry();
  if (r.active()) {
    r.forget_prefix("live.");
    r.publish("live.tooltip", std::string());
  }
  if (!ws.has_character()) {
    ImGui::TextDisabled("Open a character first.");
  } else if (morph_only(ws.rig()) && !s.recorder()) {
    ImGui::TextDisabled("No recorder for this character.");
  } else {
    if (morph_only(ws.rig()))
      text_wrapped_disabled(
          "This character has only blend shapes: there is no plan, every joint part you "
          "plug in (or the simulator's) is a free joint for the Blend shapes tab's mapping.");
    draw_connect(s, ws);
    draw_parts(s, ws);
    draw_virtual_device(s, ws);
    if (!s.live_error.empty()) text_wrapped_coloured(ImVec4(1, 0.4f, 0.3f, 1), s.live_error);
    if (s.session) {
      const FillWords fill = s.session->live().fill_words();
      ImGui::TextWrapped("%s", fill.text.c_str());
      item_tooltip(("Method: " + fill.method + "\n" + kFillTip).c_str());
      if (ScriptRegistry& r = script_registry(); r.active()) r.publish("live.fill_text", fill.text);
      publish_item_point("live.fill");
    }
    ImGui::Checkbox("Character follows the device", &s.drive_character);
    if (s.live_drives) ImGui::TextWrapped("The device drives the character: the clip player is paused.");
    draw_recording(s, ws);
    if (!s.message.empty()) {
      ImGui::TextWrapped("%s", s.message.c_str());
      if (r.active()) {
        const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
        r.publish("live.message_outside_px", static_cast<double>(layout_item_outside(
                                                 ImGui::GetCurrentWindowRead(), lo.x, lo.y, hi.x, hi.y)));
      }
    }
    keep_news_in_view(s, ws);
  }
  if (r.active()) {  // the state after this frame's clicks
    r.publish("live.source", std::string(source_word(s.source)));
    r.publish("live.bound", s.session != nullptr && s.session->bound());
    r.publish("live.export_path", std::string(s.export_path));
    r.publish("live.message", s.message);
    r.publish("live.connect_error", s.connect_error);
    r.publish("live.error", s.live_error);
  }
}

void update_live(LivePanelState& s, Workspace& ws, double dt) {
  s.clock += dt;
  rebuild_live(s, ws);
  s.live_drives = false;
  ws.live_drives_pose = false;
  if (!s.session || !live_plan(s, ws)) return;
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
  ws.blend_shapes.free_joints = session.free_joint_angles();

  // Playback of the selected take wins over live input when playing or scrubbed (not while recording).
  Recorder& rec = *s.recorder();
  const Take* sel = rec.find_take(s.selected_take);
  if (sel && !rec.recording() && !sel->keys.empty() && (s.playing || !live_input)) {
    if (s.playing) {
      s.play_time += dt;
      if (s.play_time > sel->duration()) s.play_time = 0;
    }
    std::vector<Eigen::Quaterniond> rot;
    std::vector<Eigen::Vector3d> tr;
    Pose p = session.live().pose();
    sample_take(*sel, s.play_time, rot, tr, &p.weights);
    for (size_t j = 0; j < rot.size() && j < p.local.size(); ++j) p.local[j].rotation = rot[j];
    for (size_t r = 0; r < tr.size(); ++r) p.local[session.live().roots()[r]].translation = tr[r];
    ws.show_pose(std::move(p));
    return;
  }
  if (live_input && s.drive_character) {
    // The live pose's one forward-kinematics and skinning pass feeds the renderer directly.
    s.live_drives = true;
    ws.playback.playing = false;
    ws.live_drives_pose = true;
    ws.show_skinned_pose(session.live().pose(), session.live().world(), session.live().skinning());
    // The weights the mapping gives the device's pose: a channel key of the take being recorded (the
    // session keys the bones; the weights are the window's).
    if (rec.recording() && rec.morph_count() > 0 &&
        static_cast<int>(ws.blend_shapes.shown().size()) == rec.morph_count()) {
      TakeKey key;
      key.partial = true;
      key.time = (s.source == LiveSource::kVirtual ? s.clock : device_clock(s)) - s.take_start;
      key.weights = ws.blend_shapes.shown();
      if (Status st = rec.add_key(std::move(key)); !st) s.message = st.error();
    }
  }
}

}  // namespace tangible::app
