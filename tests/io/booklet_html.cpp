// io/booklet_html: the booklet page. Invalid inputs first (picture count, printed parts without the command
// that makes them), then the "Printed parts" table of a DIY kit: every file linked relative to the page.
#include "io/booklet_html.h"

#include "test_support.h"

using namespace tangible;

namespace {

AssemblyInstructions two_steps() {
  AssemblyInstructions a;
  a.steps.resize(2);
  a.steps[0].label = "S1";
  a.steps[0].kind_name = "Y splitter";
  a.steps[0].text = "Start with Y splitter S1.";
  a.steps[1].label = "J1";
  a.steps[1].kind_name = "joint";
  a.steps[1].parent_part = 0;
  a.steps[1].parent_label = "S1";
  a.steps[1].text = "Plug joint J1 into outlet 1 of Y splitter S1.";
  a.bill = {{"joint", 1, 10, {"J1"}}, {"Y splitter", 1, 2, {"S1"}}};
  return a;
}

}  // namespace

TEST_CASE("booklet_html: mismatched pictures and printed parts without a command are errors", "[booklet]") {
  io::BookletInfo info;
  info.step_images = {"step-01.png"};
  CHECK(io::booklet_html(two_steps(), info).error() == "booklet: 1 step images for 2 steps");
  info.step_images.clear();
  info.printed = {{"joint", "parts/joint_cross.stl", 1}};
  CHECK(io::booklet_html(two_steps(), info).error() ==
        "booklet: printed parts without the command that makes their files");
  const auto dir = test::scratch_dir("booklet_html");
  CHECK(io::write_booklet_html(two_steps(), info, (dir / "index.html").string()).error() ==
        (dir / "index.html").string() + ": booklet: printed parts without the command that makes their files");
}

TEST_CASE("booklet_html: the printed parts of a DIY kit, linked relative to the page", "[booklet]") {
  io::BookletInfo info;
  info.title = "Assembly instructions";
  Result<std::string> moulded = io::booklet_html(two_steps(), info);
  REQUIRE(moulded);
  CHECK(moulded->find("Printed parts") == std::string::npos);  // the paper's parts are not printed

  info.printed = {{"joint", "parts/joint_inlet_cap.stl", 1},
                  {"joint", "parts/joint_cross.stl", 1},
                  {"Y splitter", "parts/splitter_Y&1.stl", 1}};
  info.printed_command = "tangible parts --kit kit.json -o parts";
  Result<std::string> html = io::booklet_html(two_steps(), info);
  REQUIRE(html);
  CHECK(html->find("<h2>Printed parts</h2>") != std::string::npos);
  CHECK(html->find("Make the files first") != std::string::npos);
  CHECK(html->find("<code class=\"command\">tangible parts --kit kit.json -o parts</code>") != std::string::npos);
  CHECK(html->find("<tr data-kind=\"joint\" data-file=\"parts/joint_cross.stl\" data-prints=\"1\"><td>joint</td>"
                   "<td><a href=\"parts/joint_cross.stl\">joint_cross.stl</a></td><td>1</td></tr>") !=
        std::string::npos);
  CHECK(html->find("<a href=\"parts/splitter_Y&amp;1.stl\">splitter_Y&amp;1.stl</a>") != std::string::npos);
  info.printed_present = true;
  html = io::booklet_html(two_steps(), info);
  REQUIRE(html);
  CHECK(html->find("The files are in the folder beside this page") != std::string::npos);
  CHECK(html->find("Make the files first") == std::string::npos);
}
