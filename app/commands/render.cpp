// `tangible render RIG [--plan PLAN] [--pose CLIP:TIME] -o FILE.png [--size WxH]`: draws the character
// offscreen (EGL surfaceless, no X server needed), optionally posed at a clip time and with the plan's
// device highlighted, and saves a PNG. For docs, tests and people without a display.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "app/command.h"
#include "core/rig/clip_sampling.h"
#include "core/rig/morphing.h"
#include "io/gltf_import.h"
#include "io/plan_json.h"
#include "render/character_scene.h"
#include "render/image_io.h"
#include "render/offscreen_context.h"
#include "render/render_target.h"

namespace tangible::app {
namespace {

struct RenderOptions {
  std::string rig, plan, pose, out, size = "1280x800";
  float yaw = 0.6f, pitch = 0.35f;  // radians
  int samples = 4;
};

int fail_render(const std::string& message) {
  std::fprintf(stderr, "tangible: error: %s\n", message.c_str());
  return 1;
}

int run_render(const RenderOptions& o) {
  int width = 0, height = 0;
  char tail = 0;
  if (std::sscanf(o.size.c_str(), "%dx%d%c", &width, &height, &tail) != 2 || width <= 0 || height <= 0)
    return fail_render("--size " + o.size + ": expected WIDTHxHEIGHT, e.g. 1280x800");
  auto rig = io::import_gltf(o.rig);
  if (!rig) return fail_render(rig.error());
  Pose pose = bind_pose(rig->skeleton);
  if (!o.pose.empty()) {
    const size_t colon = o.pose.rfind(':');  // clip names may contain ':'; the time is after the last one
    if (colon == std::string::npos) return fail_render("--pose " + o.pose + ": expected CLIP:TIME, e.g. Walk:0.5");
    const std::string name = o.pose.substr(0, colon);
    char* end = nullptr;
    const double time = std::strtod(o.pose.c_str() + colon + 1, &end);
    if (end == o.pose.c_str() + colon + 1 || *end != '\0') return fail_render("--pose " + o.pose + ": TIME is not a number");
    int clip = -1;
    for (size_t c = 0; c < rig->clips.size(); ++c)
      if (rig->clips[c].name == name) clip = static_cast<int>(c);
    if (clip < 0) {
      std::string names;
      for (const Clip& c : rig->clips) names += (names.empty() ? "" : ", ") + c.name;
      return fail_render(o.rig + ": no clip named '" + name + "' (clips: " + (names.empty() ? "none" : names) + ")");
    }
    pose = sample_clip(rig->skeleton, rig->clips[clip], time);
    sample_clip_weights(rig->mesh.morphs, rig->clips[clip], time, pose.weights);  // its blend shapes too
  }
  auto context = render::OffscreenContext::create();
  if (!context) return fail_render(context.error());
  auto scene = render::CharacterScene::create(*rig);
  if (!scene) return fail_render(scene.error());
  if (Status s = (*scene)->set_pose(pose); !s) return fail_render(s.error());
  if (!o.plan.empty()) {
    auto plan = io::read_plan(o.plan);
    if (!plan) return fail_render(plan.error());
    for (const PlanPart& part : plan->parts)
      if (part.joint >= rig->skeleton.joint_count())
        return fail_render(o.plan + ": part " + part.label + " names joint " + std::to_string(part.joint) + " but " + o.rig +
                    " has " + std::to_string(rig->skeleton.joint_count()));
    (*scene)->set_marks(render::bone_marks_from_plan(*plan, rig->skeleton.joint_count()));
  }
  auto target = render::RenderTarget::create(width, height, o.samples);
  if (!target) return fail_render(target.error());
  render::SceneRenderer renderer;
  (*scene)->add_to(renderer);
  render::OrbitCamera camera;
  camera.yaw = o.yaw;
  camera.pitch = o.pitch;
  (*scene)->frame_camera(camera, static_cast<float>(width) / static_cast<float>(height));
  target->bind();
  renderer.render(camera, width, height, static_cast<float>(height) / 800.0f, 0.0);
  if (Status s = render::check_gl("render"); !s) return fail_render(s.error());
  if (Status s = render::write_png(o.out, target->read_pixels()); !s) return fail_render(s.error());
  std::fprintf(stderr, "tangible: wrote %s (%dx%d, %s)\n", o.out.c_str(), width, height,
               (*context)->description().c_str());
  return 0;
}

const RegisterCommand register_render{{"render", "Render a character offscreen to PNG (no display needed)",
                           [](CLI::App& cmd) -> Runner {
                             auto o = std::make_shared<RenderOptions>();
                             cmd.add_option("rig", o->rig, "Character (.glb or .gltf)")->required();
                             cmd.add_option("--plan", o->plan, "Device plan JSON: highlight its joints and splitters");
                             cmd.add_option("--pose", o->pose, "CLIP:TIME, e.g. Walk:0.5 (default: bind pose)");
                             cmd.add_option("-o,--out", o->out, "Output PNG")->required();
                             cmd.add_option("--size", o->size, "WIDTHxHEIGHT (default 1280x800)");
                             cmd.add_option("--yaw", o->yaw, "Camera yaw about +Y, radians (default 0.6)");
                             cmd.add_option("--pitch", o->pitch, "Camera pitch, radians (default 0.35)");
                             cmd.add_option("--samples", o->samples, "Multisampling (default 4; 1 = off)");
                             return [o] { return run_render(*o); };
                           }}};

}  // namespace
}  // namespace tangible::app
