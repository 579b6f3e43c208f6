#include "render/ground_grid.h"

#include <cmath>

namespace tangible::render {

Result<std::shared_ptr<GroundGrid>> GroundGrid::create() {
  auto batch = ColorBatch::create();
  if (!batch) return Error{batch.error()};
  auto grid = std::make_shared<GroundGrid>();
  grid->batch_ = std::move(*batch);
  grid->place(glm::vec3(0.0f), 0.0f, 2.0f);
  return grid;
}

void GroundGrid::place(const glm::vec3& center, float height, float size) {
  size = size > 1e-6f ? size : 1.0f;
  const float raw = size / 6.0f;  // about 6 cells across the character
  const float decade = std::pow(10.0f, std::floor(std::log10(raw)));
  const float m = raw / decade;
  const float cell = decade * (m < 1.5f ? 1.0f : m < 3.5f ? 2.0f : 5.0f);
  const int half = 20;
  extent_ = cell * half;
  center_ = glm::vec3(std::round(center.x / cell) * cell, height, std::round(center.z / cell) * cell);
  batch_.clear();
  const glm::vec4 minor(0.55f, 0.57f, 0.62f, 0.35f), major(0.70f, 0.72f, 0.78f, 0.6f);
  for (int i = -half; i <= half; ++i) {
    const glm::vec4& c = (i % 5 == 0) ? major : minor;
    const float o = i * cell;
    batch_.line(center_ + glm::vec3(o, 0, -extent_), center_ + glm::vec3(o, 0, extent_), c);
    batch_.line(center_ + glm::vec3(-extent_, 0, o), center_ + glm::vec3(extent_, 0, o), c);
  }
}

void GroundGrid::draw(const FrameContext& frame) {
  glDepthMask(GL_FALSE);  // the grid never hides the character
  batch_.draw(frame.view_projection, center_, extent_);
  glDepthMask(GL_TRUE);
}

}  // namespace tangible::render
