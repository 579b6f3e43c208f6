// GroundGrid: a draw pass with grid lines on the horizontal plane y = height, fading out with distance.
#pragma once

#include "core/common/result.h"
#include "render/color_batch.h"
#include "render/scene_renderer.h"

namespace tangible::render {

class GroundGrid : public DrawPass {
 public:
  static Result<std::shared_ptr<GroundGrid>> create();
  const char* name() const override { return "grid"; }
  // Centres the grid under `center` (world xz), at world height `height`, with cells a "nice" size
  // (1, 2 or 5 x 10^k world units) for a character `size` units across.
  void place(const glm::vec3& center, float height, float size);
  void draw(const FrameContext& frame) override;

 private:
  ColorBatch batch_;
  glm::vec3 center_{0.0f};
  float extent_ = 1.0f;
};

}  // namespace tangible::render
