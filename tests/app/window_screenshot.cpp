// The window end to end under a virtual X server (`xvfb-run -a`): the app opens a character, runs a
// reduction through the UI code path (--auto-reduce presses Reduce), and saves its own window
// (--screenshot). The picture must show the character and the panels, and the reduction must have
// produced a device (the app exits non-zero otherwise).
#include <cstdlib>
#include <filesystem>
#include <string>

#include "record_support.h"
#include "render/image_io.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

bool have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

// Runs the window on `character` with a private config folder (recent files) and returns the PNG path.
fs::path screenshot(const fs::path& character, const std::string& name, const std::string& extra = "") {
  const fs::path dir = test::scratch_dir("window_" + name);
  const fs::path png = dir / (name + ".png");
  // detect_leaks=0: under the sanitizer build, Mesa's dlopen'ed llvmpipe/X driver leaks ~5 KB at exit from a
  // module LeakSanitizer cannot name (so no suppression can match it); our own code's leaks are covered by
  // every other test. No effect on builds without sanitizers.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") +
                          " timeout 900 xvfb-run -a -s '-screen 0 1400x900x24' " + test::quote(test::tangible_exe()) +
                          " " + test::quote(character) + " --screenshot " + test::quote(png) + " --frames 4 " + extra +
                          " > " + test::quote(dir / "log.txt") + " 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(cmd);
  REQUIRE(status == 0);
  return png;
}

// Checks the window picture: the side panel (ImGui's dark panel with text) on the left and a character
// (many colours, away from the flat background) in the 3D view on the right.
void check_window_image(const fs::path& png) {
  auto image = render::read_png(png.string());
  INFO(image.error());
  REQUIRE(image.ok());
  CHECK(image->width == 1280);
  CHECK(image->height == 800);
  const render::ImageStats all = render::image_stats(*image);
  CHECK(all.distinct_colors > 500);
  CHECK(all.luminance_stddev > 10.0);
  // The 3D view: right of the 380-point panel. Count pixels that differ from its background colour.
  render::Image view;
  view.width = image->width - 420;
  view.height = image->height - 100;
  for (int y = 50; y < 50 + view.height; ++y)
    for (int x = 420; x < image->width; ++x)
      for (int c = 0; c < 4; ++c) view.rgba.push_back(image->rgba[4 * (size_t(y) * image->width + x) + c]);
  CHECK(render::image_stats(view).distinct_colors > 200);
  // Saturated pixels (the mesh's base colours and the device highlight), which neither the grey grid nor the
  // ImGui panels have.
  int saturated = 0;
  for (size_t i = 0; i < view.rgba.size(); i += 4) {
    const int r = view.rgba[i], g = view.rgba[i + 1], b = view.rgba[i + 2];
    saturated += std::max({r, g, b}) - std::min({r, g, b}) > 60;
  }
  CHECK(saturated > 2000);
}

}  // namespace

TEST_CASE("window: a missing character shows the error and the screenshot still works", "[app][window]") {
  if (!have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dir = test::scratch_dir("window_missing");
  const fs::path png = dir / "missing.png";
  // detect_leaks=0: under the sanitizer build, Mesa's dlopen'ed llvmpipe/X driver leaks ~5 KB at exit from a
  // module LeakSanitizer cannot name (so no suppression can match it); our own code's leaks are covered by
  // every other test. No effect on builds without sanitizers.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 XDG_CONFIG_HOME=" + test::quote(dir / "config") + " timeout 300 xvfb-run -a " +
                          test::quote(test::tangible_exe()) + " " + test::quote(dir / "nope.glb") +
                          " --screenshot " + test::quote(png) + " --frames 3 > " + test::quote(dir / "log.txt") +
                          " 2>&1";
  // The load error makes the run fail (exit 1), but the window opened and saved itself with the error shown.
  CHECK(std::system(cmd.c_str()) != 0);
  REQUIRE(fs::exists(png));
  auto image = render::read_png(png.string());
  REQUIRE(image.ok());
  int red = 0;  // the error box is dark red
  for (size_t i = 0; i < image->rgba.size(); i += 4)
    red += image->rgba[i] > 90 && image->rgba[i + 1] < 40 && image->rgba[i + 2] < 40;
  CHECK(red > 1000);
}

TEST_CASE("window: demo dragon, reduced through the UI", "[app][window]") {
  if (!have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path dragon = test::source_dir() / "assets/dragon.glb";
  REQUIRE(fs::exists(dragon));
  const fs::path png = screenshot(dragon, "dragon", "--auto-reduce");
  check_window_image(png);
}

TEST_CASE("window: a corpus model, reduced through the UI", "[app][window][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!have_xvfb()) {
    TANGIBLE_SKIP("xvfb-run is not installed");
  }
  const fs::path horse = test::corpus_dir() / "QuaterniusHorse/Horse.glb";
  const fs::path png = screenshot(horse, "horse", "--auto-reduce");
  check_window_image(png);
}
