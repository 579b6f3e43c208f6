#include "app/model/session_export.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace tangible::app {

std::vector<Take> exportable_takes(const Recorder& recorder, std::vector<std::string>* left_out) {
  std::vector<Take> takes;
  for (const Take& t : recorder.takes()) {
    if (t.keys.empty()) {
      if (left_out) left_out->push_back("take '" + t.name + "' not exported: it has no keys");
    } else if (recorder.recording() && t.id == recorder.current_take()) {
      if (left_out) left_out->push_back("take '" + t.name + "' not exported: it is still recording");
    } else {
      takes.push_back(t);
    }
  }
  return takes;
}

Result<io::AnimationExportReport> write_takes_file(const Rig& rig, const std::vector<Take>& takes,
                                                   const std::string& path, double tolerance_degrees) {
  if (path.empty()) return Error{"no export path: the character has no output folder"};
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  if (ec) return Error{folder.string() + ": cannot create the folder: " + ec.message()};
  io::AnimationExportOptions opt;
  opt.reduction_tolerance_degrees = tolerance_degrees;
  return io::export_gltf_with_takes(rig, takes, path, opt);
}

ActionResult export_session(Document& doc, const std::string& to) {
  const Recorder& rec = doc.takes.recorder();
  Report report;
  const std::vector<Take> takes = exportable_takes(rec, &report.warnings);
  if (takes.empty())
    return Error{rec.takes().empty() ? std::string("no takes to export: record a take or set a key first")
                                     : "nothing exported: " + report.warnings.front()};
  const std::string path = to.empty() ? doc.export_path : to;
  auto r = write_takes_file(doc.rig(), takes, path, doc.export_tolerance_degrees);
  if (!r.ok()) return Error{r.error()};
  if (Status s = doc.takes.mark_exported(takes); !s) report.warnings.push_back(s.error());
  char text[160];
  std::snprintf(text, sizeof text, "exported %zu take(s), %lld of %lld keys to ", takes.size(),
                r->keys_written, r->keys_recorded);
  report.message = text + path;
  for (const std::string& repair : r->repairs) report.warnings.push_back("repaired in the source: " + repair);
  if (!r->decompressed.empty()) report.warnings.push_back(r->decompressed);
  return report;
}

}  // namespace tangible::app
