#include "app/model/session_export.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "io/gltf_animation_export.h"

namespace tangible::app {

ActionResult export_session(Document& doc) {
  const Recorder& rec = doc.takes.recorder();
  std::vector<Take> takes;
  Report report;
  for (const Take& t : rec.takes()) {
    if (t.keys.empty())
      report.warnings.push_back("take '" + t.name + "' not exported: it has no keys");
    else if (rec.recording() && t.id == rec.current_take())
      report.warnings.push_back("take '" + t.name + "' not exported: it is still recording");
    else
      takes.push_back(t);
  }
  if (takes.empty())
    return Error{rec.takes().empty() ? std::string("no takes to export: record a take or set a key first")
                                     : "nothing exported: " + report.warnings.front()};
  if (doc.export_path.empty()) return Error{"no export path: the character has no output folder"};
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(doc.export_path).parent_path(), ec);
  if (ec)
    return Error{std::filesystem::path(doc.export_path).parent_path().string() +
                 ": cannot create the folder: " + ec.message()};
  io::AnimationExportOptions opt;
  opt.reduction_tolerance_degrees = doc.export_tolerance_degrees;
  auto r = io::export_gltf_with_takes(doc.rig(), takes, doc.export_path, opt);
  if (!r.ok()) return Error{r.error()};
  if (Status s = doc.takes.mark_exported(takes); !s) report.warnings.push_back(s.error());
  char text[160];
  std::snprintf(text, sizeof text, "exported %zu take(s), %lld of %lld keys to ", takes.size(),
                r->keys_written, r->keys_recorded);
  report.message = text + doc.export_path;
  for (const std::string& repair : r->repairs) report.warnings.push_back("repaired in the source: " + repair);
  if (!r->decompressed.empty()) report.warnings.push_back(r->decompressed);
  return report;
}

}  // namespace tangible::app
