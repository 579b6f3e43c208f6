#include "app/import_note_words.h"

#include <cstdio>

namespace tangible::app {

NoteWords plain_import_note(const std::string& note) {
  // io/gltf_skeleton.cpp: "N of M joints have a default node pose that differs from the bind pose (largest
  // rotation A deg, largest translation T file units); the rest pose is the bind pose, clips play over ..."
  int n = 0, m = 0;
  double degrees = 0.0;
  if (note.find("default node pose that differs from the bind pose") != std::string::npos &&
      std::sscanf(note.c_str(), "%d of %d joints", &n, &m) == 2) {
    const size_t at = note.find("largest rotation ");
    if (at != std::string::npos) std::sscanf(note.c_str() + at, "largest rotation %lf", &degrees);
    char text[320];
    std::snprintf(text, sizeof text,
                  "%d of the %d bones stand a little differently in the file's scene than in the pose the "
                  "character was modelled in (up to %.0f\xC2\xB0). Nothing to do: the device is designed on "
                  "the modelled pose, and the clips play as the file says.",
                  n, m, degrees);
    return {text, note};
  }
  return {note, ""};
}

}  // namespace tangible::app
