// MorphBuffers: a mesh's morph targets on the GPU, the two buffer textures the skinned mesh's vertex shader
// reads (render/skinned_mesh_renderer.cpp, layout render/morph_texels.h): every delta (RGBA32F, static) and
// the list of targets with a non-zero weight (RGBA32I, rewritten by set_weights). Default-constructed: no
// morphs (nothing bound, no weights accepted but the empty list). Needs a current GL 3.3 context for its
// whole life; movable, not copyable.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/result.h"
#include "render/gl.h"
#include "render/gl_program.h"
#include "render/morph_texels.h"

namespace tangible::render {

class MorphBuffers {
 public:
  MorphBuffers() = default;
  // Uploads the layout's deltas (then frees them and its vertex references: the vertex attributes are the
  // caller's) and makes room for every group and target in the active list; all weights at their defaults.
  static Result<MorphBuffers> upload(MorphTexels layout);
  ~MorphBuffers() { release(); }
  MorphBuffers(MorphBuffers&& other) noexcept { *this = std::move(other); }
  MorphBuffers& operator=(MorphBuffers&& other) noexcept;
  MorphBuffers(const MorphBuffers&) = delete;
  MorphBuffers& operator=(const MorphBuffers&) = delete;

  // #M weights in channel order, or empty for every channel's default (see SkinnedMeshRenderer::set_weights).
  Status set_weights(const std::vector<float>& weights);
  // Binds the two textures to units 2 and 3 for `program` (in use), when any target is active; unbind undoes.
  void bind(const GlProgram& program) const;
  void unbind() const;

  int channel_count() const { return layout_.channel_count(); }  // #M
  int active_count() const { return active_; }                    // targets with a non-zero weight now

 private:
  void release();
  GLuint delta_buffer_ = 0, delta_texture_ = 0, active_buffer_ = 0, active_texture_ = 0;
  MorphTexels layout_;  // its deltas freed once uploaded
  std::vector<int32_t> staging_;
  int active_ = 0;
};

}  // namespace tangible::render
