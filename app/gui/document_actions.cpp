#include "app/gui/document_actions.h"

#include "app/model/session_export.h"

namespace tangible::app {

std::string export_document(Workspace& ws, const std::string& to) {
  if (!ws.doc()) {
    ws.status_line = "no character open: nothing to export";
    ws.last_export_ok = false;
    return ws.status_line;
  }
  const ActionResult r = export_session(*ws.doc(), to);
  ws.last_export_ok = r.ok();
  ws.status_line = r.ok() ? r->line() : "not exported: " + r.error();
  ws.doc()->message = ws.status_line;
  return ws.status_line;
}

bool last_export_ok(const Workspace& ws) { return ws.last_export_ok; }

UnsavedWork unsaved_work(const Workspace& ws) {
  UnsavedWork w;
  w.plan = ws.plan.has_value() && ws.plan_unsaved;
  w.mapping = ws.has_character() && ws.blend_shapes.unsaved;
  w.sample_poses = ws.has_character() && ws.hand_poses_unsaved;
  w.takes = ws.doc() ? ws.doc()->takes.unexported_count() : 0;
  return w;
}

void discard_document_takes(Workspace& ws) {
  if (!ws.doc()) return;
  if (Status s = ws.doc()->takes.discard(); !s) ws.status_line = s.error();
}

}  // namespace tangible::app
