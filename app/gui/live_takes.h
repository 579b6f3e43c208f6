// The Live tab's takes: the crash journal of the recorder's events, the Record take / Key buttons, the take
// list with its timeline, and the export. The public entry points (discard_takes, unexported_take_count,
// export_all_takes, record_blocked_reason) are declared in live_panel.h; these are the panel's own.
#pragma once

#include "app/gui/live_panel.h"
#include "core/common/result.h"

namespace tangible::app {

// Opens the character's journal (s.journal_path) when there is none yet, starting it with the recorder's
// snapshot.
Status ensure_journal(LivePanelState& s);
// Hands the recorder's pending events to the journal (edits outside a live take: keys, renames); an error
// goes to s.message.
void flush_journal(LivePanelState& s);
// The takes a crashed session left in this character's journal (once per character).
void recover_takes_once(LivePanelState& s);
// Seconds on the device's clock (the serial reader's), else the panel's (virtual device, playback).
double device_clock(const LivePanelState& s);
// Record take / Key / Stop, the take list and the export, then the journal flush. Needs s.recorder.
void draw_takes(LivePanelState& s, Workspace& ws);

}  // namespace tangible::app
