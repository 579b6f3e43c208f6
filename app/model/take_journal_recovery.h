// The window's take journal (one per character, beside its outputs): a crashed session's takes come back
// from it when the character is opened again; takes the user chose to discard go with their journal, so
// that nothing brings them back. Apart from the drawing (live_panel.cpp calls these) so that the rules can
// be tested without a window.
#pragma once

#include <memory>
#include <string>

#include "core/common/result.h"
#include "core/live/recorder.h"
#include "io/take_journal.h"

namespace tangible::app {

// Replays into `recorder` the takes of the journal at `path`, as a crashed session left it. Returns how
// many takes `recorder` holds afterwards; 0 when there is no journal, or one of another skeleton (left
// alone). Errors: the journal's (read_take_journal's message names the file).
[[nodiscard]] Result<int> recover_journal_takes(Recorder& recorder, const std::string& path);

// Discards every take: ends a recording, deletes the takes from `recorder` (their events are dropped, not
// journaled), closes `journal` (may be null) and deletes the journal file at `path` and its temporary,
// so that recover_journal_takes finds nothing. Errors: a file that exists but cannot be removed.
[[nodiscard]] Status discard_journal_takes(Recorder& recorder,
                                           std::unique_ptr<io::TakeJournalWriter>& journal,
                                           const std::string& path);

}  // namespace tangible::app
