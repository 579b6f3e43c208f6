// import_note_words: an import note (ImportReport::notes, as `tangible info` prints it) said for a novice in
// the window: what it means for them, with the file's technical wording kept as the details (a tooltip).
#pragma once

#include <string>

namespace tangible::app {

struct NoteWords {
  std::string text;     // plain words ("7 of the 19 bones stand a little differently ...")
  std::string details;  // the note as the importer wrote it ("" when `text` is that note)
};

// Notes it does not know are returned as they are.
NoteWords plain_import_note(const std::string& note);

}  // namespace tangible::app
