#include "app/gui/file_browser.h"

#include <imgui.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "app/gui/shortcuts.h"
#include "app/gui/ui_script.h"

namespace fs = std::filesystem;

namespace tangible::app {

FileBrowser::FileBrowser(std::vector<std::string> extensions) : extensions_(std::move(extensions)) {}

void FileBrowser::open(const std::string& start_folder) {
  std::error_code ec;
  list(fs::is_directory(start_folder, ec) ? start_folder : fs::current_path(ec).string());
  open_request_ = true;
}

void FileBrowser::list(const std::string& folder) {
  std::error_code ec;
  folder_ = fs::absolute(folder, ec).lexically_normal().string();
  dirs_.clear();
  files_.clear();
  error_.clear();
  selected_ = -1;
  std::snprintf(path_field_, sizeof path_field_, "%s", folder_.c_str());
  for (fs::directory_iterator it(folder_, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code e2;
    if (it->is_directory(e2)) {
      dirs_.push_back(name);
    } else {
      std::string lower = name;
      std::transform(lower.begin(), lower.end(), lower.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      const auto ends_with = [&](const std::string& end) {
        return lower.size() > end.size() && lower.compare(lower.size() - end.size(), end.size(), end) == 0;
      };
      if (std::any_of(extensions_.begin(), extensions_.end(), ends_with)) files_.push_back(name);
    }
  }
  if (ec) error_ = folder_ + ": " + ec.message();
  std::sort(dirs_.begin(), dirs_.end());
  std::sort(files_.begin(), files_.end());
}

bool FileBrowser::draw(const char* title) {
  if (open_request_) {
    ImGui::OpenPopup(title);
    open_request_ = false;
  }
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x * 0.6f, vp->Size.y * 0.7f), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f), ImGuiCond_Appearing,
                          ImVec2(0.5f, 0.5f));
  bool done = false;
  shown_ = ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_NoSavedSettings);
  if (!shown_) return false;
  if (ScriptRegistry& r = script_registry(); r.active()) {
    std::string names;
    for (const auto& f : files_) names += f + "\n";
    r.publish("open_dialog.folder", folder_);
    r.publish("open_dialog.files", names);
    r.publish("open_dialog.file_count", static_cast<double>(files_.size()));
  }
  if (ImGui::Button("Up")) list(fs::path(folder_).parent_path().string());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputText("##path", path_field_, sizeof path_field_, ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::error_code ec;
    if (fs::is_directory(path_field_, ec)) {
      list(path_field_);
    } else if (fs::is_regular_file(path_field_, ec)) {
      picked_ = path_field_;
      done = true;
    } else {
      error_ = std::string(path_field_) + ": no such file or folder";
    }
  }
  if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", error_.c_str());
  const float footer = ImGui::GetFrameHeightWithSpacing() * 1.3f;
  ImGui::BeginChild("entries", ImVec2(0, -footer), true);
  std::string go_into;
  for (const auto& d : dirs_)
    if (ImGui::Selectable(("[dir] " + d).c_str(), false, ImGuiSelectableFlags_AllowDoubleClick)) go_into = d;
  for (int i = 0; i < static_cast<int>(files_.size()); ++i) {
    if (ImGui::Selectable(files_[i].c_str(), selected_ == i, ImGuiSelectableFlags_AllowDoubleClick)) {
      selected_ = i;
      if (ImGui::IsMouseDoubleClicked(0)) {
        picked_ = (fs::path(folder_) / files_[i]).string();
        done = true;
      }
    }
  }
  ImGui::EndChild();
  if (!go_into.empty()) list((fs::path(folder_) / go_into).string());
  ImGui::BeginDisabled(selected_ < 0);
  if (ImGui::Button("Open") && selected_ >= 0 && selected_ < static_cast<int>(files_.size())) {
    picked_ = (fs::path(folder_) / files_[selected_]).string();
    done = true;
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  bool close = done;
  if (ImGui::Button("Cancel") || shortcut_pressed(Shortcut::kEscape, false)) close = true;
  if (close) {
    ImGui::CloseCurrentPopup();
    shown_ = false;
  }
  ImGui::EndPopup();
  return done;
}

}  // namespace tangible::app
