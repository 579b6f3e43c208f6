#include "app/model/document.h"

#include <cctype>
#include <filesystem>

#include "app/output_location.h"
#include "core/live/recorder.h"

namespace fs = std::filesystem;

namespace tangible::app {

namespace {

std::string document_stem(const Rig& rig) {
  return rig.source_path.empty() ? std::string("character") : fs::path(rig.source_path).stem().string();
}

std::string journal_path_in(const std::string& folder, const Rig& rig) {
  return folder.empty() ? std::string()
                        : (fs::path(folder) / (document_stem(rig) + ".takes.journal")).string();
}

}  // namespace

Document::Document(std::shared_ptr<const Rig> rig, std::string opened_from, std::string output_folder)
    : takes(Recorder::for_skeleton(rig->skeleton, rig->mesh.morph_channel_count()),
            journal_path_in(output_folder, *rig)),
      rig_(std::move(rig)),
      opened_from_(std::move(opened_from)),
      output_folder_(std::move(output_folder)) {
  // A VRM avatar's takes go into a .vrm (the export keeps its VRM extensions), every other character's into a .glb.
  std::string ext = fs::path(rig_->source_path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!output_folder_.empty())
    export_path = (fs::path(output_folder_) / (stem() + (ext == ".vrm" ? "-takes.vrm" : "-takes.glb"))).string();
}

std::string Document::stem() const { return document_stem(*rig_); }

std::unique_ptr<Document> document_for(std::shared_ptr<const Rig> rig, const std::string& opened_from,
                                       Report* report) {
  auto doc = std::make_unique<Document>(std::move(rig), opened_from, output_folder_for(opened_from));
  ActionResult recovered = doc->takes.recover();
  doc->message = outcome_line(recovered);
  if (report) *report = recovered.ok() ? recovered.value() : Report{recovered.error(), {}};
  return doc;
}

}  // namespace tangible::app
