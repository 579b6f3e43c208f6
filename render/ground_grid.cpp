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
  // The fade reaches alpha 0 at `extent_` from the centre, so each line is cut to that circle: the same
  // picture (up to one-pixel shifts of faint far lines) without rasterising the invisible ends, about a
  // fifth of the length; the outermost lines had nothing visible at all.
  for (int i = -half + 1; i < half; ++i) {
    const glm::vec4& c = (i % 5 == 0) ? major : minor;
    const float o = i * cell;
    const float h = std::sqrt(extent_ * extent_ - o * o);
    batch_.line(center_ + glm::vec3(o, 0, -h), center_ + glm::vec3(o, 0, h), c);
    batch_.line(center_ + glm::vec3(-h, 0, o), center_ + glm::vec3(h, 0, o), c);
  }
}

void GroundGrid::draw(const FrameContext& frame) {
  glDepthMask(GL_FALSE);  // the grid never hides the character
  batch_.draw(frame.view_projection, center_, extent_);
  glDepthMask(GL_TRUE);
}

}  // namespace tangible::render
