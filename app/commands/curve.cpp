// `tangible curve RIG [--kit KIT] --max-joints N [--plot FILE.png]`: error versus number of joints (the
// paper's Fig. 7) as CSV on stdout; with --plot, also a line plot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <stb_image_write.h>  // via tangible_render (PkgConfig::STB)

#include "app/command.h"
#include "app/rig_with_poses.h"
#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"

namespace tangible::app {
namespace {

struct CurveOptions {
  std::string rig, kit, plot, poses;
  int max_joints = 10, threads = 0, max_samples = 64;
  double max_angle = 60.0;
  double marker_weight = ErrorModelOptions{}.marker_weight;  // mu of Eq. 1; 0 = positions only (the paper)
};

// A small RGB canvas with lines and 3x5 digits, enough for an honest plot.
struct Canvas {
  int w, h;
  std::vector<unsigned char> px;
  Canvas(int w_, int h_) : w(w_), h(h_), px(static_cast<size_t>(w_) * h_ * 3, 255) {}
  void dot(int x, int y, int r, int g, int b) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    unsigned char* p = &px[(static_cast<size_t>(y) * w + x) * 3];
    p[0] = r, p[1] = g, p[2] = b;
  }
  void line(double x0, double y0, double x1, double y1, int r, int g, int b, int thick = 1) {
    const int steps = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      const int x = static_cast<int>(std::lround(x0 + (x1 - x0) * t)), y = static_cast<int>(std::lround(y0 + (y1 - y0) * t));
      for (int dx = -thick / 2; dx <= thick / 2; ++dx)
        for (int dy = -thick / 2; dy <= thick / 2; ++dy) dot(x + dx, y + dy, r, g, b);
    }
  }
  void text(int x, int y, const std::string& s, int scale = 2) {
    static const char* font[] = {"111101101101111", "010110010010111", "111001111100111", "111001111001111",
                                 "101101111001001", "111100111001111", "111100111101111", "111001001001001",
                                 "111101111101111", "111101111001111"};
    for (char ch : s) {
      if (ch >= '0' && ch <= '9') {
        const char* f = font[ch - '0'];
        for (int r = 0; r < 5; ++r)
          for (int c = 0; c < 3; ++c)
            if (f[r * 3 + c] == '1')
              for (int a = 0; a < scale; ++a)
                for (int b = 0; b < scale; ++b) dot(x + c * scale + a, y + r * scale + b, 0, 0, 0);
      } else if (ch == '.') {
        for (int a = 0; a < scale; ++a)
          for (int b = 0; b < scale; ++b) dot(x + scale + a, y + 4 * scale + b, 0, 0, 0);
      }
      x += 4 * scale;
    }
  }
};

bool write_plot(const std::vector<CurvePoint>& pts, const std::string& path) {
  Canvas c(640, 400);
  const int left = 60, right = 620, top = 20, bottom = 360;
  const int n = static_cast<int>(pts.size());
  const double xmax = std::max(1, n - 1);
  auto X = [&](double k) { return left + (right - left) * k / xmax; };
  auto Y = [&](double v) { return bottom - (bottom - top) * std::clamp(v, 0.0, 1.0); };
  for (int i = 0; i <= 10; ++i) c.line(left, Y(i / 10.0), right, Y(i / 10.0), 225, 225, 225);
  c.line(left, top, left, bottom, 0, 0, 0);
  c.line(left, bottom, right, bottom, 0, 0, 0);
  for (int i = 0; i <= 10; i += 2) c.text(10, static_cast<int>(Y(i / 10.0)) - 5, i == 10 ? "1.0" : "0." + std::to_string(i));
  for (int k = 0; k < n; ++k) {
    c.line(X(k), bottom, X(k), bottom + 5, 0, 0, 0);
    c.text(static_cast<int>(X(k)) - 4, bottom + 10, std::to_string(pts[k].joints));
  }
  // Objective ratio (blue), position-error ratio (orange), joints-only greedy ratio (grey).
  for (int k = 1; k < n; ++k) {
    c.line(X(k - 1), Y(pts[k - 1].greedy_ratio), X(k), Y(pts[k].greedy_ratio), 150, 150, 150, 2);
    c.line(X(k - 1), Y(pts[k - 1].position_ratio), X(k), Y(pts[k].position_ratio), 230, 120, 20, 2);
    c.line(X(k - 1), Y(pts[k - 1].ratio), X(k), Y(pts[k].ratio), 30, 80, 200, 3);
  }
  return stbi_write_png(path.c_str(), c.w, c.h, 3, c.px.data(), c.w * 3) != 0;
}

int run_curve(const CurveOptions& o) {
  const std::string kit_path = o.kit.empty() ? assets_dir() + "/kits/default.json" : o.kit;
  Result<Kit> kit = io::read_kit(kit_path);
  if (!kit) {
    std::fprintf(stderr, "tangible curve: %s\n", kit.error().c_str());
    return 1;
  }
  Result<Rig> rig = load_rig_with_poses(o.rig, o.poses, "curve");
  if (!rig) {
    std::fprintf(stderr, "tangible curve: %s\n", rig.error().c_str());
    return 1;
  }
  ReductionOptions ro;
  ro.threads = o.threads;
  ro.max_samples = o.max_samples;
  ro.max_splitter_angle_deg = o.max_angle;
  ro.error.marker_weight = o.marker_weight;
  ro.progress = [](const ReductionProgress& p) {
    if (p.phase == "curve") std::fprintf(stderr, "\rcurve %d / %d joints   ", p.done, p.total), std::fflush(stderr);
  };
  Result<std::vector<CurvePoint>> pts = error_curve(*rig, *kit, o.max_joints, ro);
  std::fprintf(stderr, "\n");
  if (!pts) {
    std::fprintf(stderr, "tangible curve: %s\n", pts.error().c_str());
    return 1;
  }
  std::printf("joints,error,ratio,position_ratio,greedy_ratio\n");
  for (const CurvePoint& p : *pts)
    std::printf("%d,%.9g,%.6f,%.6f,%.6f\n", p.joints, p.error, p.ratio, p.position_ratio, p.greedy_ratio);
  if (!o.plot.empty() && !write_plot(*pts, o.plot)) {
    std::fprintf(stderr, "tangible curve: %s: cannot write the plot\n", o.plot.c_str());
    return 1;
  }
  return 0;
}

RegisterCommand register_curve{{"curve", "Print device error versus number of joints (CSV), optionally plot it",
                     [](CLI::App& cmd) -> Runner {
                       auto o = std::make_shared<CurveOptions>();
                       cmd.add_option("rig", o->rig, "Rigged character (.glb/.gltf)")->required();
                       cmd.add_option("--poses", o->poses, kPosesOptionHelp);
                       cmd.add_option("--kit", o->kit, "Kit file (default: assets/kits/default.json); its joint count is replaced");
                       cmd.add_option("--max-joints", o->max_joints, "Largest number of joints (default 10)");
                       cmd.add_option("--plot", o->plot, "Also draw the curve into this PNG");
                       cmd.add_option("--threads", o->threads, "Worker threads (0 = one per core)");
                       cmd.add_option("--max-samples", o->max_samples, "Sample poses used (0 = all; default 64)");
                       cmd.add_option("--max-angle", o->max_angle, "Splitter outlet filter in degrees (default 60)");
                       cmd.add_option("--marker-weight", o->marker_weight,
                                      "Weight of the twist markers in the objective (default 0.5; 0 = node positions only, as in the paper)")
                           ->check(CLI::NonNegativeNumber);
                       return [o] { return run_curve(*o); };
                     }}};

}  // namespace
}  // namespace tangible::app
