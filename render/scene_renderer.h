// SceneRenderer: one frame = clear, then an ordered list of draw passes, each given the same FrameContext.
// The app, headless exports and later features (assembly-instruction drawing, live-mode gizmos) extend a
// frame by adding their own DrawPass; nothing here knows about any particular pass.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/orbit_camera.h"

namespace tangible::render {

// Everything a pass needs to draw one frame. World frame: glTF scene space.
struct FrameContext {
  glm::mat4 view{1.0f}, projection{1.0f};
  glm::mat4 view_projection{1.0f};
  glm::vec3 eye{0.0f};      // camera position, world
  int width = 1, height = 1;  // framebuffer pixels
  float pixel_scale = 1.0f;   // framebuffer pixels per UI point (high-DPI); sizes in pixels scale by it
  double time = 0.0;          // seconds since the renderer started, for animated overlays
};

class DrawPass {
 public:
  virtual ~DrawPass() = default;
  virtual const char* name() const = 0;
  virtual void draw(const FrameContext& frame) = 0;
  bool enabled = true;
};

class SceneRenderer {
 public:
  // Passes draw in insertion order; `after` (a pass name) inserts right after that pass instead.
  void add_pass(std::shared_ptr<DrawPass> pass, const std::string& after = "");
  void remove_pass(const std::string& name);

  glm::vec4 clear_color{0.16f, 0.17f, 0.20f, 1.0f};

  // Draws into the bound framebuffer (viewport 0, 0, width, height). Leaves depth test off and blending on,
  // the state ImGui expects.
  void render(const OrbitCamera& camera, int width, int height, float pixel_scale, double time) {
    render(camera, 0, 0, width, height, pixel_scale, time);
  }
  // The same into the sub-rectangle (x, y, width, height) of the framebuffer (GL pixels, origin bottom left);
  // only that rectangle is cleared.
  void render(const OrbitCamera& camera, int x, int y, int width, int height, float pixel_scale, double time);

  // The FrameContext that render() builds for `camera`.
  static FrameContext make_frame(const OrbitCamera& camera, int width, int height, float pixel_scale, double time);

 private:
  std::vector<std::shared_ptr<DrawPass>> passes_;
};

}  // namespace tangible::render
