// `tangible library-sheet RIG... -o FILE.png [--cell WxH] [--columns N]`: the contact sheet of the built-in
// humanoid pose library (core/humanoid/pose_library.h, issue 26): every pose retargeted onto each humanoid
// given, drawn offscreen (EGL surfaceless, no display) in a labelled grid. One block per pose (its name
// above it) holding one cell per character, left to right in the order given; the header names them.
// Each cell frames the posed character's skin (its skinned vertices), so a lying or kneeling pose stays in
// view; no ground grid, no skeleton overlay.
// docs/images/pose-library.png is made with it (docs/humanoid.md gives the command line).
#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/caption_text.h"
#include "app/command.h"
#include "app/ui_font_file.h"
#include "core/humanoid/pose_library.h"
#include "core/rig/forward_kinematics.h"
#include "io/gltf_import.h"
#include "render/character_scene.h"
#include "render/gl_program.h"
#include "render/image_io.h"
#include "render/offscreen_context.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"

namespace tangible::app {
namespace {

struct SheetOptions {
  std::vector<std::string> rigs;
  std::string out, cell = "112x150";
  int columns = 5;  // pose blocks per row
  int samples = 4;  // multisampling
};

constexpr int kLabelHeight = 30;   // pixels above each block: the pose's name
constexpr int kHeaderHeight = 36;  // pixels on top: the characters' names
constexpr int kGap = 8;            // pixels between blocks
constexpr uint8_t kPaper = 250;    // the sheet's grey level outside the cells

int fail_sheet(const std::string& message) {
  std::fprintf(stderr, "tangible library-sheet: error: %s\n", message.c_str());
  return 1;
}

// `text` drawn 18 pixels high in a strip `width` x `height` of paper (draw_caption sizes its title by the
// picture's height: a 384-pixel picture gives 18 pixels; the strip is its top).
Result<render::Image> label_strip(const std::string& font, const std::string& text, int width, int height) {
  render::Image tall{width, 384, std::vector<uint8_t>(static_cast<size_t>(width) * 384 * 4, kPaper)};
  if (Status s = draw_caption(tall, font, text, ""); !s) return Error{s.error()};
  tall.rgba.resize(static_cast<size_t>(width) * height * 4);
  tall.height = height;
  return tall;
}

void blit(render::Image& into, const render::Image& from, int x0, int y0) {
  for (int y = 0; y < from.height && y0 + y < into.height; ++y)
    std::copy_n(&from.rgba[4 * static_cast<size_t>(y) * from.width],
                4 * std::min(from.width, into.width - x0),
                &into.rgba[4 * (static_cast<size_t>(y0 + y) * into.width + x0)]);
}

int run_sheet(const SheetOptions& o) {
  int cw = 0, ch = 0;
  char tail = 0;
  if (std::sscanf(o.cell.c_str(), "%dx%d%c", &cw, &ch, &tail) != 2 || cw < 16 || ch < 16)
    return fail_sheet("--cell " + o.cell + ": expected WIDTHxHEIGHT of at least 16x16, e.g. 112x150");
  if (o.columns < 1) return fail_sheet("--columns " + std::to_string(o.columns) + ": expected at least 1");
  const std::string font = ui_font_file();
  if (font.empty())
    return fail_sheet("no TrueType font installed for the labels (fonts-dejavu-core, or $TANGIBLE_FONT)");
  std::vector<Rig> rigs;
  for (const std::string& path : o.rigs) {
    auto rig = io::import_gltf(path);
    if (!rig) return fail_sheet(rig.error());
    if (!rig->humanoid.is_humanoid())
      return fail_sheet(path + " is not a humanoid (the library's poses are for humanoids; `tangible info " +
                        path + "` says what is missing)");
    rigs.push_back(std::move(rig.value()));
  }
  auto context = render::OffscreenContext::create();
  if (!context) return fail_sheet(context.error());
  auto target = render::RenderTarget::create(cw, ch, o.samples);
  if (!target) return fail_sheet(target.error());

  const int poses = library_pose_count(), r_count = static_cast<int>(rigs.size());
  const int block_w = cw * r_count, rows = (poses + o.columns - 1) / o.columns;
  const int width = o.columns * block_w + (o.columns - 1) * kGap;
  const int height = kHeaderHeight + rows * (kLabelHeight + ch) + (rows - 1) * kGap;
  render::Image sheet{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 4, kPaper)};
  std::string names;
  for (const std::string& path : o.rigs)
    names += (names.empty() ? "" : ", ") + std::filesystem::path(path).stem().string();
  auto header = label_strip(
      font, std::to_string(poses) + " built-in humanoid poses on " + names + " (left to right in each block)",
      width, kHeaderHeight);
  if (!header) return fail_sheet(header.error());
  blit(sheet, *header, 0, 0);
  const auto block_origin = [&](int k) {
    return std::pair<int, int>{(k % o.columns) * (block_w + kGap),
                               kHeaderHeight + (k / o.columns) * (kLabelHeight + ch + kGap)};
  };
  for (int k = 0; k < poses; ++k) {
    auto label = label_strip(font, std::string(library_pose_name(k)), block_w, kLabelHeight);
    if (!label) return fail_sheet(label.error());
    const auto [x, y] = block_origin(k);
    blit(sheet, *label, x, y);
  }
  for (int r = 0; r < r_count; ++r) {
    const Rig& rig = rigs[r];
    auto scene = render::CharacterScene::create(rig);
    if (!scene) return fail_sheet(scene.error());
    render::SceneRenderer renderer;
    (*scene)->add_to(renderer);
    renderer.remove_pass("grid");  // the character alone, on a light ground: a smaller, plainer sheet
    renderer.remove_pass("skeleton");
    renderer.clear_color = {0.86f, 0.88f, 0.91f, 1.0f};
    Matrix4dVector world;
    const std::vector<SamplePose> library = library_sample_poses(rig.skeleton, rig.humanoid);
    for (int k = 0; k < poses; ++k) {
      Pose pose = library[k].pose;
      if (Status s = (*scene)->set_pose(pose); !s) return fail_sheet(o.rigs[r] + ": " + s.error());
      // Frame the posed skin: the box of the skinned vertices (linear blend skinning of the bind mesh; the
      // joints when the character has no mesh), 5% larger.
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
      const Matrix4dVector& skin = (*scene)->skin();
      const SkinnedMesh& mesh = rig.mesh;
      for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) {
        const Eigen::Vector4d bind(mesh.positions(v, 0), mesh.positions(v, 1), mesh.positions(v, 2), 1.0);
        Eigen::Vector4d at = Eigen::Vector4d::Zero();
        for (int i = 0; i < kMaxInfluences; ++i)
          if (mesh.weights(v, i) > 0) at += mesh.weights(v, i) * (skin[mesh.joints(v, i)] * bind);
        lo = lo.cwiseMin(at.head<3>());
        hi = hi.cwiseMax(at.head<3>());
      }
      if (mesh.positions.rows() == 0) {
        forward_kinematics(rig.skeleton, pose, world);
        const Eigen::MatrixX3d p = joint_positions(world);
        lo = p.colwise().minCoeff().transpose();
        hi = p.colwise().maxCoeff().transpose();
      }
      const Eigen::Vector3d mid = 0.5 * (lo + hi);
      const Eigen::Vector3d half =
          0.525 * (hi - lo) + Eigen::Vector3d::Constant(1e-3 * bind_diagonal(rig.skeleton));
      render::OrbitCamera camera;
      camera.yaw = 0.5f;
      camera.pitch = 0.2f;
      camera.frame(glm::vec3(mid.x() - half.x(), mid.y() - half.y(), mid.z() - half.z()),
                   glm::vec3(mid.x() + half.x(), mid.y() + half.y(), mid.z() + half.z()),
                   static_cast<float>(cw) / static_cast<float>(ch));
      target->bind();
      renderer.render(camera, cw, ch, static_cast<float>(ch) / 800.0f, 0.0);
      if (Status s = render::check_gl("library-sheet"); !s) return fail_sheet(s.error());
      const auto [x, y] = block_origin(k);
      blit(sheet, target->read_pixels(), x + r * cw, y + kLabelHeight);
    }
  }
  if (Status s = render::write_png(o.out, sheet); !s) return fail_sheet(s.error());
  std::fprintf(stderr,
               "tangible library-sheet: wrote %s (%dx%d: %d poses x %d characters, cells %dx%d, %s)\n",
               o.out.c_str(), width, height, poses, r_count, cw, ch, (*context)->description().c_str());
  return 0;
}

const RegisterCommand register_library_sheet{
    {"library-sheet",
     "Draw the built-in humanoid poses on one or more humanoids into one PNG (a contact sheet)",
     [](CLI::App& cmd) -> Runner {
       auto o = std::make_shared<SheetOptions>();
       cmd.add_option("rigs", o->rigs, "Humanoid characters (.glb, .gltf, .vrm), one cell each per pose")
           ->required();
       cmd.add_option("-o,--out", o->out, "Output PNG")->required();
       cmd.add_option("--cell", o->cell, "Cell size WIDTHxHEIGHT in pixels (default 112x150)");
       cmd.add_option("--columns", o->columns, "Pose blocks per row (default 5)");
       cmd.add_option("--samples", o->samples, "Multisampling (default 4; 1 = off)");
       return [o] { return run_sheet(*o); };
     }}};

}  // namespace
}  // namespace tangible::app
