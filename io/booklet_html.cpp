#include "io/booklet_html.h"

#include <fstream>

namespace tangible::io {
namespace {

const char* kStyle = R"(
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; max-width: 980px; margin: 2em auto;
       padding: 0 1em; color: #1e2126; background: #fbfaf7; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
.facts { color: #555; margin-top: 0; }
img { max-width: 100%; height: auto; border: 1px solid #ddd; border-radius: 6px; background: #f6f5f2; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
th, td { border: 1px solid #ccc; padding: 0.35em 0.8em; text-align: left; }
th { background: #eeece6; }
.step { border-top: 2px solid #e2dfd6; padding-top: 0.8em; margin-top: 1.2em; page-break-inside: avoid; }
.step h3 { margin: 0 0 0.3em; }
.rest { background: #fff4d6; border-left: 4px solid #f0b400; padding: 0.3em 0.7em; }
.bone { color: #666; font-size: 0.92em; }
code.command { background: #eeece6; padding: 0.1em 0.4em; border-radius: 3px; }
)";

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

Result<std::string> booklet_html(const AssemblyInstructions& steps, const BookletInfo& info) {
  if (!info.step_images.empty() && info.step_images.size() != steps.steps.size())
    return Error{"booklet: " + std::to_string(info.step_images.size()) + " step images for " +
                 std::to_string(steps.steps.size()) + " steps"};
  if (!info.printed.empty() && info.printed_command.empty())
    return Error{"booklet: printed parts without the command that makes their files"};
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<title>" + html_escape(info.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  h += "<h1>" + html_escape(info.title) + "</h1>\n";
  if (!info.facts.empty()) {
    h += "<p class=\"facts\">";
    for (size_t i = 0; i < info.facts.size(); ++i) h += (i ? "<br>" : "") + html_escape(info.facts[i]);
    h += "</p>\n";
  }
  if (!info.overview_image.empty())
    h += "<figure><img src=\"" + html_escape(info.overview_image) +
         "\" alt=\"The assembled device beside the character\"><figcaption>The assembled device in its rest "
         "pose; each line joins a part to the bone it drives.</figcaption></figure>\n";

  h += "<h2>Bill of parts</h2>\n<table class=\"bill\">\n<tr><th>Part</th><th>Used</th><th>In the kit</th>"
       "<th>Labels</th></tr>\n";
  for (const BillLine& line : steps.bill) {
    std::string labels;
    for (size_t i = 0; i < line.labels.size(); ++i) labels += (i ? ", " : "") + line.labels[i];
    h += "<tr data-kind=\"" + html_escape(line.kind_name) + "\" data-count=\"" + std::to_string(line.count) +
         "\"><td>" + html_escape(line.kind_name) + "</td><td>" + std::to_string(line.count) + "</td><td>" +
         std::to_string(line.in_kit) + "</td><td>" + html_escape(labels) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (steps.phantom_count > 0)
    h += "<p class=\"facts\">" + std::to_string(steps.phantom_count) +
         " branch point(s) of the design need no splitter: the joint there plugs straight on.</p>\n";
  if (!info.printed.empty()) {
    h += "<h2>Printed parts</h2>\n<p>The bodies of this kit are printed (binary STL, millimetres, each in its "
         "part's frame; print settings, boards, sensors and magnets: docs/hardware-diy.md). ";
    h += info.printed_present ? "The files are in the folder beside this page; to make them again, run "
                              : "Make the files first: in the folder of this page, run ";
    h += "<code class=\"command\">" + html_escape(info.printed_command) + "</code></p>\n";
    h += "<table class=\"printed\">\n<tr><th>Part</th><th>File</th><th>Print</th></tr>\n";
    for (const BookletPrintedPiece& p : info.printed) {
      const std::string name = p.file.substr(p.file.find_last_of('/') + 1);
      h += "<tr data-kind=\"" + html_escape(p.part_kind) + "\" data-file=\"" + html_escape(p.file) +
           "\" data-prints=\"" + std::to_string(p.prints) + "\"><td>" + html_escape(p.part_kind) +
           "</td><td><a href=\"" + html_escape(p.file) + "\">" + html_escape(name) + "</a></td><td>" +
           std::to_string(p.prints) + "</td></tr>\n";
    }
    h += "</table>\n";
  }
  h += "<p>Outlets are numbered on each splitter. In every picture the new part is in full colour, pulled out "
       "of the outlet it goes into (marked with a yellow ring); the parts already built are pale.</p>\n";

  h += "<h2>Steps</h2>\n";
  for (size_t i = 0; i < steps.steps.size(); ++i) {
    const AssemblyStep& s = steps.steps[i];
    const std::string outlet = s.parent_part >= 0 ? std::to_string(s.parent_outlet + 1) : "";
    h += "<section class=\"step\" id=\"step-" + std::to_string(i + 1) + "\" data-part=\"" + html_escape(s.label) +
         "\" data-kind=\"" + html_escape(s.kind_name) + "\" data-parent=\"" + html_escape(s.parent_label) +
         "\" data-outlet=\"" + outlet + "\">\n";
    h += "<h3>Step " + std::to_string(i + 1) + " of " + std::to_string(steps.steps.size()) + ": " +
         html_escape(s.label) + " (" + html_escape(s.kind_name) + ")</h3>\n";
    if (!info.step_images.empty() && !info.step_images[i].empty())
      h += "<img src=\"" + html_escape(info.step_images[i]) + "\" alt=\"Step " + std::to_string(i + 1) + "\">\n";
    h += "<p class=\"text\">" + html_escape(s.text) + "</p>\n";
    if (s.set_rest) h += "<p class=\"rest\">" + html_escape(s.rest_text) + "</p>\n";
    h += "</section>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

Status write_booklet_html(const AssemblyInstructions& steps, const BookletInfo& info, const std::string& path) {
  Result<std::string> html = booklet_html(steps, info);
  if (!html) return Error{path + ": " + html.error()};
  std::ofstream f(path, std::ios::binary);
  if (!f) return Error{path + ": cannot open for writing"};
  f << *html;
  f.close();
  if (!f) return Error{path + ": write failed"};
  return {};
}

}  // namespace tangible::io
