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

struct BookletInfo {
  std::string title;                     // "Tangible device for Fox.glb"
  std::vector<std::string> facts;        // one line each under the title ("Kit: default", ...)
  std::string overview_image;            // relative file name, "" for none
  std::vector<std::string> step_images;  // #steps relative file names ("" for none)
};

// Fails when step_images is non-empty and its size differs from the number of steps.
Result<std::string> booklet_html(const AssemblyInstructions& steps, const BookletInfo& info);
Status write_booklet_html(const AssemblyInstructions& steps, const BookletInfo& info, const std::string& path);

// HTML text escaping (&, <, >, ", ').
std::string html_escape(const std::string& text);

}  // namespace tangible::io
