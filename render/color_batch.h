// ColorBatch: immediate-style coloured geometry (lines, triangles, round points) rebuilt on the CPU each
// frame and drawn in one call per primitive type. The building block of the grid, the skeleton overlay and
// later overlays (assembly instructions, live-mode gizmos). Positions in world space.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/common/result.h"
#include "render/gl_program.h"

namespace tangible::render {

class ColorBatch {
 public:
  static Result<ColorBatch> create();
  ColorBatch() = default;
  ~ColorBatch();
  ColorBatch(ColorBatch&& other) noexcept;
  ColorBatch& operator=(ColorBatch&& other) noexcept;

  void clear();
  void line(const glm::vec3& a, const glm::vec3& b, const glm::vec4& color);
  void line(const glm::vec3& a, const glm::vec3& b, const glm::vec4& color_a, const glm::vec4& color_b);
  void triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec4& color);
  void point(const glm::vec3& p, const glm::vec4& color, float size_pixels);
  bool empty() const { return lines_.empty() && triangles_.empty() && points_.empty(); }

  // Draws triangles, then lines, then points. `fade_distance` > 0 fades colours out with the distance from
  // `fade_center` (for the ground grid). Depth and blend state are the caller's.
  void draw(const glm::mat4& view_projection, const glm::vec3& fade_center = glm::vec3(0.0f),
            float fade_distance = 0.0f) const;

 private:
  struct Vertex {
    glm::vec3 position;
    glm::vec4 color;
    float size;
  };
  void release();
  void upload_and_draw(const std::vector<Vertex>& vertices, GLenum mode, bool points) const;
  GlProgram program_;
  GLuint vao_ = 0, vbo_ = 0;
  std::vector<Vertex> lines_, triangles_, points_;
};

}  // namespace tangible::render
