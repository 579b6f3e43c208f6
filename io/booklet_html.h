// booklet_html: the assembly-instruction booklet as one self-contained HTML page (inline CSS, no script,
// no network resource): title, overview picture, bill of parts, then one section per step with its
// picture and text. Pictures are referenced by relative file name, so the folder can be moved or zipped.
// Each step section carries data-part / data-parent / data-outlet attributes (outlet 1-based, "" for the
// base) so tests and tools can read the steps back without parsing prose.
#pragma once

#include <string>
#include <vector>

#include "core/device/assembly_steps.h"
#include "core/common/result.h"

namespace tangible::io {

// A printed body (kits with Kit::printed_housings, the DIY kit): one STL file of `tangible parts` and how
// many prints of it this device needs.
struct BookletPrintedPiece {
  std::string part_kind;  // the bill's kind name: "joint", "Y splitter"
  std::string file;       // relative to the booklet: "parts/joint_cross.stl"
  int prints = 0;         // pieces to print for this device (pieces per part x parts used)
};

struct BookletInfo {
  std::string title;                     // "Tangible device for Fox.glb"
  std::vector<std::string> facts;        // one line each under the title ("Kit: default", ...)
  std::string overview_image;            // relative file name, "" for none
  std::vector<std::string> step_images;  // #steps relative file names ("" for none)
  std::vector<BookletPrintedPiece> printed;  // empty: moulded parts, no "Printed parts" section
  std::string printed_command;               // how to make the files, run in the booklet's folder
  bool printed_present = false;              // the files were written beside the booklet
};

// Fails when step_images is non-empty and its size differs from the number of steps, or when printed pieces
// come without the command that makes them. Printed pieces: a "Printed parts" table (data-kind, data-file,
// data-prints on each row) linking every file.
Result<std::string> booklet_html(const AssemblyInstructions& steps, const BookletInfo& info);
Status write_booklet_html(const AssemblyInstructions& steps, const BookletInfo& info, const std::string& path);

// HTML text escaping (&, <, >, ", ').
std::string html_escape(const std::string& text);

}  // namespace tangible::io
