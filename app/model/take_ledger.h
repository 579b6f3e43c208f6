// TakeLedger: a document's recorded takes (the Live tab's, the puppet's keys, the sliders') with what has
// become of them: the crash journal every edit goes to, and which takes are exported as they stand now.
// The export marks (a small file beside the journal, "<journal>.exported": one line "take-id fingerprint"
// per exported take) let a recovered take that was exported before a crash or a quit come back as
// exported, not as unsaved work.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/model/report.h"
#include "core/common/result.h"
#include "core/live/recorder.h"
#include "io/take_journal.h"

namespace tangible::app {

// A take's content in 64 bits (FNV-1a over its name and its keys' times, rotations, translations and
// weights, the rotations and translations as the 32-bit floats the journal keeps): an exported take whose
// fingerprint changed has been edited since; one replayed from the journal keeps it.
uint64_t take_fingerprint(const Take& take);

// The export marks file of the journal at `journal_path`.
std::string export_marks_path(const std::string& journal_path);
// Reads the marks (take id -> fingerprint). A missing file is no marks. Errors name the file and line.
[[nodiscard]] Result<std::map<int, uint64_t>> read_export_marks(const std::string& path);
// Writes them (replacing the file through path + ".tmp").
[[nodiscard]] Status write_export_marks(const std::string& path, const std::map<int, uint64_t>& marks);

class TakeLedger {
 public:
  // `journal_path` "" keeps no journal (tests, a character without a folder).
  TakeLedger(Recorder recorder, std::string journal_path);

  Recorder& recorder() { return recorder_; }
  const Recorder& recorder() const { return recorder_; }
  const std::string& journal_path() const { return journal_path_; }

  // Opens the journal when there is none yet, starting it with the recorder's snapshot.
  [[nodiscard]] Status ensure_journal();
  // Appends `events` (a live session's) to the journal.
  [[nodiscard]] Status append(const std::vector<RecorderEvent>& events);
  // Hands the recorder's pending events (key edits, renames) to the journal.
  [[nodiscard]] Status flush();
  // The takes a crashed (or quit) session left in the journal, with their export marks. Once per ledger;
  // the report says how many came back and how many of them are unsaved.
  [[nodiscard]] ActionResult recover();
  // Forgets every take, deletes the journal and its marks, so that nothing comes back.
  [[nodiscard]] Status discard();

  bool exported(const Take& take) const;  // exported as it stands now
  int unexported_count() const;           // takes recorded or changed since their export
  // Marks `takes` exported (as they stand now) and writes the marks beside the journal.
  [[nodiscard]] Status mark_exported(const std::vector<Take>& takes);

 private:
  Recorder recorder_;
  std::string journal_path_;
  std::unique_ptr<io::TakeJournalWriter> journal_;
  std::map<int, uint64_t> exported_;  // take id -> its fingerprint at its last export
  bool recovered_ = false;
};

}  // namespace tangible::app
