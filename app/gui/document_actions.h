// The window's calls of the application model's document actions (app/model/): each runs the action on the
// open document and puts its outcome, with its warnings, on the status line, so that every tab's button, a
// menu item, a shortcut and the unsaved-work question report the same way.
#pragma once

#include <string>

#include "app/gui/unsaved_work.h"
#include "app/gui/workspace.h"

namespace tangible::app {

// File > Export (Ctrl+E): the character with every take of the session into the document's export path
// (app/model/session_export.h); `to` "" : there, else that file (a script's). Returns the status line it
// set ("exported 2 take(s) ..." or the error).
std::string export_document(Workspace& ws, const std::string& to = "");
// True when the last export_document succeeded (for the unsaved-work question's Save).
bool last_export_ok(const Workspace& ws);
// What Quit / Open / New would lose: the plan and mapping not saved, the takes not exported.
UnsavedWork unsaved_work(const Workspace& ws);
// The unsaved-work question's Discard: forgets every take and deletes the document's journal and its marks,
// so that opening the character again recovers nothing (a crash, with no answer, leaves the journal).
void discard_document_takes(Workspace& ws);

}  // namespace tangible::app
