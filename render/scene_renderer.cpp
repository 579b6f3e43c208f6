#include "render/scene_renderer.h"

#include <algorithm>

#include "render/gl.h"

namespace tangible::render {

void SceneRenderer::add_pass(std::shared_ptr<DrawPass> pass, const std::string& after) {
  auto it = passes_.end();
  if (!after.empty()) {
    it = std::find_if(passes_.begin(), passes_.end(), [&](const auto& p) { return after == p->name(); });
    if (it != passes_.end()) ++it;
  }
  passes_.insert(it, std::move(pass));
}

void SceneRenderer::remove_pass(const std::string& name) {
  std::erase_if(passes_, [&](const auto& p) { return name == p->name(); });
}

FrameContext SceneRenderer::make_frame(const OrbitCamera& camera, int width, int height, float pixel_scale,
                                       double time) {
  FrameContext f;
  f.width = std::max(width, 1);
  f.height = std::max(height, 1);
  f.view = camera.view();
  f.projection = camera.projection(static_cast<float>(f.width) / static_cast<float>(f.height));
  f.view_projection = f.projection * f.view;
  f.eye = camera.eye();
  f.pixel_scale = pixel_scale;
  f.time = time;
  return f;
}

void SceneRenderer::render(const OrbitCamera& camera, int x, int y, int width, int height, float pixel_scale,
                           double time) {
  const FrameContext frame = make_frame(camera, width, height, pixel_scale, time);
  glViewport(x, y, frame.width, frame.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, frame.width, frame.height);
  glClearColor(clear_color.r, clear_color.g, clear_color.b, clear_color.a);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  for (const auto& pass : passes_) {
    if (!pass->enabled) continue;
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    pass->draw(frame);
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
}

}  // namespace tangible::render
