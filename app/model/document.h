// Document: everything that belongs to the one character open in the window (or driven by a command), apart
// from how it is drawn: the character, where its outputs go, its takes and their saved/exported state (with
// the crash journal), the keyframe cursor of the take the Pose tab edits, the one undo history of its edits
// and the last action's message. Opening another character makes a new Document (the window's Workspace
// holds the current one), so nothing of the previous character survives: its time cursor, keys, message,
// export path and undo history go with it.
//
// No ImGui, GLFW or GL here (app/model/ is tested without a display).
#pragma once

#include <memory>
#include <string>

#include "app/model/take_ledger.h"
#include "app/model/undo_stack.h"
#include "core/live/recorder.h"
#include "core/rig/rig.h"

namespace tangible::app {

// Where the next key goes in the keyframe take the Pose tab edits.
struct KeyCursor {
  int take_id = -1;   // the keyframe take being edited (in the document's recorder), -1 before the first key
  double time = 0.0;  // seconds from the take's start: the cursor
  double key_step = 0.5;  // seconds the cursor moves after a key is set at it
  int selected_key = -1;  // index into the take's keys, -1: none
};

class Document {
 public:
  // `rig`: the opened character; `opened_from`: the file opened (its glTF, or its project); `output_folder`:
  // where its outputs go (app/output_location.h), which also holds its take journal
  // "<stem>.takes.journal" ("" : no journal, no default export path).
  Document(std::shared_ptr<const Rig> rig, std::string opened_from, std::string output_folder);

  const Rig& rig() const { return *rig_; }
  std::shared_ptr<const Rig> rig_ptr() const { return rig_; }
  const std::string& opened_from() const { return opened_from_; }
  const std::string& output_folder() const { return output_folder_; }
  // The character's file name without its extension ("dragon"), "character" when it has none.
  std::string stem() const;

  // Where File > Export writes the character with every take: <output folder>/<stem>-takes.glb.
  std::string export_path;
  // Key reduction of the export: degrees of rotation error a dropped key may leave, 0 = every key.
  float export_tolerance_degrees = static_cast<float>(kDefaultKeyToleranceDegrees);
  TakeLedger takes;
  KeyCursor keys;
  UndoStack undo;
  std::string message;  // the last action's outcome on this character ("key at 0.50 s"), "" at first

 private:
  std::shared_ptr<const Rig> rig_;
  std::string opened_from_;
  std::string output_folder_;
};

// The document of `rig`, opened from `opened_from` (its glTF or project file): its outputs go to
// output_folder_for(opened_from) (the user's folder beside the file, never the program's own folders such as
// the bundled assets: app/output_location.h), and the takes a crashed or quit session left in its journal
// come back (with their export marks). `report` (may be null) gets what the recovery said.
std::unique_ptr<Document> document_for(std::shared_ptr<const Rig> rig, const std::string& opened_from,
                                       Report* report = nullptr);

}  // namespace tangible::app
