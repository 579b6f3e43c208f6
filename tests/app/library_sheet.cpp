// `tangible library-sheet` (app/commands/library_sheet.cpp, issue 26): the contact sheet of the built-in
// humanoid poses, rendered offscreen (EGL). Refusals first (a non-humanoid, a bad cell size), then one small
// rig: the PNG has the grid's size and every cell shows the character (pixels that are not the cell's
// background), every label strip some ink.
#include <filesystem>
#include <string>

#include "core/humanoid/pose_library.h"
#include "record_support.h"
#include "render/image_io.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

TEST_CASE("library-sheet refuses a character that is not a humanoid and a bad cell size", "[app][humanoid]") {
  const fs::path dir = test::scratch_dir("library_sheet_refuse");
  const std::string out = test::quote(dir / "sheet.png");
  auto r = test::run_tangible("library-sheet " + test::quote(test::source_dir() / "assets/scorpion.glb") +
                              " -o " + out);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("scorpion.glb is not a humanoid"));
  r = test::run_tangible("library-sheet " + test::quote(test::source_dir() / "assets/dancer_vrm1.vrm") +
                         " --cell 8x9 -o " + out);
  CHECK(r.status != 0);
  CHECK_THAT(r.output, Catch::Contains("--cell 8x9"));
  CHECK_FALSE(fs::exists(dir / "sheet.png"));
}

TEST_CASE("library-sheet draws every library pose on a humanoid in a labelled grid",
          "[app][humanoid][render]") {
  const fs::path dir = test::scratch_dir("library_sheet");
  const fs::path out = dir / "sheet.png";
  const int cw = 64, ch = 80, columns = 13;
  const auto r =
      test::run_tangible("library-sheet " + test::quote(test::source_dir() / "assets/dancer_vrm1.vrm") +
                         " --cell 64x80 --columns 13 --samples 1 -o " + test::quote(out));
  INFO(r.output);
  REQUIRE(r.status == 0);
  auto image = render::read_png(out.string());
  REQUIRE(image.ok());
  // The layout of app/commands/library_sheet.cpp: a 36-pixel header, blocks of a 30-pixel label over the
  // cells, 8 pixels between blocks.
  const int poses = library_pose_count(), rows = (poses + columns - 1) / columns;
  CHECK(image->width == columns * cw + (columns - 1) * 8);
  CHECK(image->height == 36 + rows * (30 + ch) + (rows - 1) * 8);
  int empty_cells = 0, blank_labels = 0;
  for (int k = 0; k < poses; ++k) {
    const int x0 = (k % columns) * (cw + 8), y0 = 36 + (k / columns) * (30 + ch + 8);
    const auto pixel = [&](int x, int y) {
      return &image->rgba[4 * (static_cast<size_t>(y) * image->width + x)];
    };
    // Cell: pixels far from its top-left pixel (the background there).
    const uint8_t* bg = pixel(x0, y0 + 30);
    int figure = 0, ink = 0;
    for (int y = y0 + 30; y < y0 + 30 + ch; ++y)
      for (int x = x0; x < x0 + cw; ++x) {
        const uint8_t* p = pixel(x, y);
        figure += std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 60;
      }
    for (int y = y0; y < y0 + 30; ++y)
      for (int x = x0; x < x0 + cw; ++x) ink += pixel(x, y)[0] < 128;
    empty_cells += figure < cw * ch / 100;  // under 1% of the cell (roll-side, seen end on: 1.9%)
    blank_labels += ink == 0;
  }
  CHECK(empty_cells == 0);
  CHECK(blank_labels == 0);
}
