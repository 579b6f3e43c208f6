// Inspect tab: the rig summary (the `tangible info` data), what the character shows (bind pose, a clip,
// the sample poses one by one), and the clip list, where ticks choose the clips whose keyframes count as
// sample poses; where the sample poses come from (this file's clips, the built-in humanoid poses, another
// file's clips: issue 26). Also the timeline bar under the 3D view.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>
#include <filesystem>

#include "app/gui/layout_check.h"
#include "app/gui/panels.h"
#include "app/gui/ui_script.h"
#include "app/import_note_words.h"
#include "core/humanoid/pose_library.h"

namespace tangible::app {

namespace {

void rig_summary(const Rig& rig) {
  const Skeleton& s = rig.skeleton;
  int deforming = 0;
  for (uint8_t d : s.deforming) deforming += d ? 1 : 0;
  std::string roots;
  for (int r : s.roots()) roots += (roots.empty() ? "" : ", ") + s.names[r];
  const ImportReport& r = rig.report;
  ImGui::TextWrapped("%s", std::filesystem::path(rig.source_path).filename().string().c_str());
  if (ImGui::BeginTable("summary", 2, ImGuiTableFlags_SizingStretchProp)) {
    const auto row = [](const char* key, const std::string& value) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", key);
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", value.c_str());
    };
    row("joints", std::to_string(s.joint_count()) + " (" + std::to_string(deforming) + " deforming, " +
                      std::to_string(s.joint_count() - deforming) + " control)");
    row("roots", std::to_string(s.roots().size()) + ": " + roots);
    row("mesh", std::to_string(rig.mesh.parts.size()) + " parts, " + std::to_string(rig.mesh.vertex_count()) +
                    " vertices, " + std::to_string(rig.mesh.triangle_count()) + " triangles");
    row("clips", std::to_string(rig.clips.size()));
    row("sample poses", std::to_string(rig.samples.size()) + " (" +
                            std::to_string(r.dropped_duplicate_poses) + " near-duplicates dropped)");
    row("fixes", std::to_string(r.renormalised_weights) + " renormalised weights, " +
                     std::to_string(r.computed_normals) + " computed normals");
    if (r.rigid_mesh_vertices) row("rigid", std::to_string(r.rigid_mesh_vertices) + " vertices on joints");
    std::string notes;  // as shown, one a line (for scripts)
    for (const auto& note : r.notes) {
      const NoteWords words = plain_import_note(note);  // plain words; the file's wording on hover
      row("note", words.text);
      if (!words.details.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", words.details.c_str());
      notes += (notes.empty() ? "" : "\n") + words.text;
    }
    if (ScriptRegistry& reg = script_registry(); reg.active()) reg.publish("inspect.notes", notes);
    layout_check_table("Inspect/summary");
    ImGui::EndTable();
  }
}

// What a sample pose not from the character's own clips is: the library pose's name, else the file it came
// from (io/sample_pose_source.h numbers such poses: clip = -1, time = their index).
std::string sample_pose_label(const Workspace& ws, const SamplePose& sp) {
  const int index = static_cast<int>(sp.time);
  if (ws.sample_poses.kind == SamplePoseKind::kLibrary && index >= 0 && index < library_pose_count())
    return std::string(library_pose_name(index)) + " (built-in)";
  if (ws.sample_poses.kind == SamplePoseKind::kFile)
    return "from " + std::filesystem::path(ws.sample_poses.path).filename().string();
  return "a pose without a clip";
}

// "Sample poses from: this file's clips / built-in humanoid poses / another file...": each choice an
// undoable edit of the document (Ctrl+Z here as in the Pose tab), saved in the project; the line under it
// says how many poses come from where.
void sample_pose_choice(Workspace& ws, UiState& ui) {
  const Rig& rig = ws.rig();
  const SamplePoseKind now = ws.sample_poses.kind;
  if (ImGui::RadioButton("this file's clips", now == SamplePoseKind::kClips))
    ws.choose_sample_poses({SamplePoseKind::kClips, ""});
  ImGui::BeginDisabled(!rig.humanoid.is_humanoid());
  if (ImGui::RadioButton("built-in humanoid poses", now == SamplePoseKind::kLibrary))
    ws.choose_sample_poses({SamplePoseKind::kLibrary, ""});
  ImGui::EndDisabled();
  if (!rig.humanoid.is_humanoid() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("The built-in poses are for humanoids; this character is not one.");
  if (ImGui::RadioButton("another file...", now == SamplePoseKind::kFile)) {
    const std::string start = now == SamplePoseKind::kFile ? ws.sample_poses.path : rig.source_path;
    ui.poses_browser.open(std::filesystem::path(start).parent_path().string());
  }
  if (ui.poses_browser.draw("Sample poses from another file"))
    ws.choose_sample_poses({SamplePoseKind::kFile, ui.poses_browser.picked()});
  if (now == SamplePoseKind::kFile)
    ImGui::TextWrapped("file: %s", std::filesystem::path(ws.sample_poses.path).filename().string().c_str());
  ImGui::TextWrapped("%s", ws.sample_poses_line.c_str());
  if (!ws.sample_poses_error.empty())
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", ws.sample_poses_error.c_str());
  const ImGuiIO& io = ImGui::GetIO();
  if (Document* doc = ws.doc();
      doc && !io.WantTextInput && !ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) {
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false))
      ws.status_line = io.KeyShift ? doc->undo.redo() : doc->undo.undo();
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) ws.status_line = doc->undo.redo();
  }
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("inspect.sample_poses_from", std::string(sample_pose_kind_name(ws.sample_poses.kind)));
    r.publish("inspect.sample_poses_file", ws.sample_poses.path);
    r.publish("inspect.sample_poses_line", ws.sample_poses_line);
    r.publish("inspect.sample_poses_error", ws.sample_poses_error);
    r.publish("inspect.sample_poses", static_cast<double>(rig.samples.size()));
  }
}

}  // namespace

void draw_inspect_tab(Workspace& ws, UiState& ui) {
  const Rig& rig = ws.rig();
  if (ImGui::CollapsingHeader("Character", ImGuiTreeNodeFlags_DefaultOpen)) rig_summary(rig);
  if (ImGui::CollapsingHeader("Sample poses from", ImGuiTreeNodeFlags_DefaultOpen))
    sample_pose_choice(ws, ui);

  if (ImGui::CollapsingHeader("Show", ImGuiTreeNodeFlags_DefaultOpen)) {
    int source = static_cast<int>(ws.source);
    ImGui::RadioButton("Bind pose", &source, static_cast<int>(PoseSource::kBind));
    ImGui::SameLine();
    ImGui::RadioButton("Clip", &source, static_cast<int>(PoseSource::kClip));
    ImGui::SameLine();
    ImGui::RadioButton("Sample poses", &source, static_cast<int>(PoseSource::kSample));
    ws.source = static_cast<PoseSource>(source);
    if (ws.source == PoseSource::kSample) {
      const auto used = ws.used_samples();
      const int n = static_cast<int>(used.size());
      if (n == 0) {
        ImGui::TextDisabled("no sample poses in the ticked clips");
      } else {
        if (ImGui::ArrowButton("prev", ImGuiDir_Left)) ws.sample_cursor = (ws.sample_cursor + n - 1) % n;
        ImGui::SameLine();
        if (ImGui::ArrowButton("next", ImGuiDir_Right)) ws.sample_cursor = (ws.sample_cursor + 1) % n;
        ImGui::SameLine();
        ImGui::SetNextItemWidth(-1);
        int shown = ws.sample_cursor + 1;
        if (ImGui::SliderInt("##sample", &shown, 1, n, "pose %d")) ws.sample_cursor = shown - 1;
        const SamplePose& sp = rig.samples[used[std::clamp(ws.sample_cursor, 0, n - 1)]];
        if (sp.clip >= 0 && sp.clip < static_cast<int>(rig.clips.size()))
          ImGui::TextWrapped("%d of %d: %s at %.2f s", ws.sample_cursor + 1, n,
                             rig.clips[sp.clip].name.c_str(), sp.time);
        else  // from the library (its pose's name) or another file's clips (numbered: clip = -1, time =
              // index)
          ImGui::TextWrapped("%d of %d: %s", ws.sample_cursor + 1, n, sample_pose_label(ws, sp).c_str());
      }
    }
  }

  if (!rig.clips.empty() && ImGui::CollapsingHeader("Clips", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("Ticked clips give the sample poses the reduction uses. Click a name to play it.");
    ImGui::PopStyleColor();
    if (ImGui::SmallButton("all")) std::fill(ws.clip_used.begin(), ws.clip_used.end(), 1);
    ImGui::SameLine();
    if (ImGui::SmallButton("none")) std::fill(ws.clip_used.begin(), ws.clip_used.end(), 0);
    if (ImGui::BeginTable("clips", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      ImGui::TableSetupColumn("use", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableSetupColumn("clip");
      ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableSetupColumn("s", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableHeadersRow();
      for (size_t c = 0; c < rig.clips.size(); ++c) {
        const Clip& clip = rig.clips[c];
        ImGui::PushID(static_cast<int>(c));
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        bool used = ws.clip_used[c] != 0;
        if (ImGui::Checkbox("##use", &used)) ws.clip_used[c] = used ? 1 : 0;
        ImGui::TableNextColumn();
        const bool playing = ws.source == PoseSource::kClip && ws.playback.clip == static_cast<int>(c);
        // Long names are cut to the column with "..."; the whole name is in the tooltip.
        std::string shown = clip.name;
        const float column = ImGui::GetContentRegionAvail().x;
        if (ImGui::CalcTextSize(shown.c_str()).x > column) {
          while (!shown.empty() && ImGui::CalcTextSize((shown + "...").c_str()).x > column) shown.pop_back();
          shown += "...";
        }
        if (ImGui::Selectable((shown + "##clip").c_str(), playing)) {
          ws.source = PoseSource::kClip;
          ws.playback.clip = static_cast<int>(c);
          ws.playback.time = 0.0;
          ws.playback.playing = true;
        }
        if (shown != clip.name && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", clip.name.c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%zu", clip.key_times.size());
        ImGui::TableNextColumn();
        ImGui::Text("%.2f", clip.duration);
        ImGui::PopID();
      }
      layout_check_table("Inspect/clips");
      ImGui::EndTable();
    }
  }
}

void draw_timeline(Workspace& ws, UiState& ui) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float left = ui.side_panel_width * ui.ui_scale;
  const float height = ImGui::GetFrameHeightWithSpacing() + 2 * ImGui::GetStyle().WindowPadding.y;
  ui.timeline_height = height / ui.ui_scale;
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + left, vp->WorkPos.y + vp->WorkSize.y - height));
  ImGui::SetNextWindowSize(ImVec2(vp->WorkSize.x - left, height));
  ImGui::SetNextWindowBgAlpha(0.75f);
  ImGui::Begin("timeline", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  if (!ws.has_character() || ws.rig().clips.empty()) {
    ImGui::TextDisabled(ws.has_character() ? "this character has no clips" : "no character");
    ImGui::End();
    return;
  }
  const char* driver = ws.live_drives_pose ? "device" : ws.puppet_drives_pose ? "puppet" : "clip";
  if (ScriptRegistry& r = script_registry(); r.active()) r.publish("timeline.driver", std::string(driver));
  if (ws.live_drives_pose || ws.puppet_drives_pose) {
    // Always clear what controls the character: not the clip player while the device or the puppet does.
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("%s",
                        ws.live_drives_pose
                            ? "The device drives the character (Live tab): the clip player is paused."
                            : "The mouse puppet poses the character (Pose tab): the clip player is paused.");
    ImGui::End();
    return;
  }
  const Rig& rig = ws.rig();
  Playback& pb = ws.playback;
  if (pb.clip < 0 || pb.clip >= static_cast<int>(rig.clips.size())) pb.clip = 0;
  if (ImGui::Button(pb.playing && ws.source == PoseSource::kClip ? "Pause" : "Play")) {
    if (ws.source != PoseSource::kClip) {
      ws.source = PoseSource::kClip;
      pb.playing = true;
    } else {
      pb.playing = !pb.playing;
    }
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(160 * ui.ui_scale);
  if (ImGui::BeginCombo("##clip", rig.clips[pb.clip].name.c_str())) {
    for (size_t c = 0; c < rig.clips.size(); ++c)
      if (ImGui::Selectable(rig.clips[c].name.c_str(), pb.clip == static_cast<int>(c))) {
        pb.clip = static_cast<int>(c);
        pb.time = 0;
        ws.source = PoseSource::kClip;
      }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  float t = static_cast<float>(pb.time);
  ImGui::SetNextItemWidth(-120 * ui.ui_scale);
  if (ImGui::SliderFloat("##time", &t, 0.0f, static_cast<float>(rig.clips[pb.clip].duration), "%.2f s")) {
    pb.time = t;
    ws.source = PoseSource::kClip;
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::SliderFloat("##speed", &pb.speed, 0.1f, 2.0f, "x%.1f");
  ImGui::End();
}

}  // namespace tangible::app
