// File > Export: the one export of a document. Writes the character (its original glTF content) with every
// take of the session that has keys (the Live tab's, the puppet's, the sliders') as glTF animations to
// Document::export_path (in the document's output folder), then marks them exported, in memory and in the
// journal's export marks: afterwards nothing recorded is unsaved, also after a restart. Every tab's Export
// button, the unsaved-work question's Save and Ctrl+E call it.
#pragma once

#include "app/model/document.h"
#include "app/model/report.h"

namespace tangible::app {

// Errors: no take has keys ("no takes to export"), the folder or file cannot be written, a take does not
// fit the character (the exporter's message). The report lists what the exporter repaired in the source and
// the takes left out (no keys, still recording) as warnings.
ActionResult export_session(Document& doc);

}  // namespace tangible::app
