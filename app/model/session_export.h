// File > Export: the one export of a document. Writes the character (its original glTF content) with every
// take of the session that has keys (the Live tab's, the puppet's, the sliders') as glTF animations to
// Document::export_path (in the document's output folder), then marks them exported, in memory and in the
// journal's export marks: afterwards nothing recorded is unsaved, also after a restart. Every tab's Export
// button, the unsaved-work question's Save and Ctrl+E call it.
#pragma once

#include <string>
#include <vector>

#include "app/model/document.h"
#include "app/model/report.h"
#include "core/live/recorder.h"
#include "io/gltf_animation_export.h"

namespace tangible::app {

// The takes of `recorder` an export writes: those with keys that are not being recorded. `left_out` (may
// be null) gets one warning per other take ("take 'x' not exported: it has no keys").
std::vector<Take> exportable_takes(const Recorder& recorder, std::vector<std::string>* left_out);
// The file-writing step of every export (File > Export and `tangible record`, app/live_host.h): `rig`'s
// original glTF content with `takes` as animations to `path` (.glb or .gltf; its folder made first), keys
// dropped where linear interpolation stays within `tolerance_degrees` (0: every key). Errors: no path, the
// folder cannot be made, the exporter's (they name the file).
[[nodiscard]] Result<io::AnimationExportReport> write_takes_file(const Rig& rig,
                                                                 const std::vector<Take>& takes,
                                                                 const std::string& path,
                                                                 double tolerance_degrees);

// Errors: no take has keys ("no takes to export"), the folder or file cannot be written, a take does not
// fit the character (the exporter's message). The report lists what the exporter repaired in the source and
// the takes left out (no keys, still recording) as warnings.
// `to` (a .glb or .gltf path) writes there instead of doc.export_path, which stays (a script's or a
// command's own output file); the takes count as exported all the same.
[[nodiscard]] ActionResult export_session(Document& doc, const std::string& to = "");

}  // namespace tangible::app
