// The Live tab's takes: the Record take / Key buttons, the take list with its timeline, and the export
// field and button (the document's one export, File > Export). The takes, their journal and export state
// are the document's (app/model/take_ledger.h).
#pragma once

#include "app/gui/live_panel.h"
#include "core/common/result.h"

namespace tangible::app {

// Hands the recorder's pending events to the document's journal (edits outside a live take: keys,
// renames); an error goes to s.message.
void flush_journal(LivePanelState& s);
// The virtual device's part picker and sliders (when it is the source), and the root placement
// (live_virtual_device.cpp).
void draw_virtual_device(LivePanelState& s, Workspace& ws);
void draw_root_placement(LivePanelState& s);
// Seconds on the device's clock (the serial reader's), else the panel's (virtual device, playback).
double device_clock(const LivePanelState& s);
// Record take / Key / Stop, the take list and the export, then the journal flush. Needs a document (s.doc).
void draw_takes(LivePanelState& s, Workspace& ws);

}  // namespace tangible::app
