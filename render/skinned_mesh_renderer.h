// SkinnedMeshRenderer: draws a core::SkinnedMesh with linear-blend skinning on the GPU.
//
// The mesh is uploaded once (positions and normals in world bind space, up to kMaxInfluences joint
// indices and weights per vertex); each frame only the #J skinning matrices change (world frame,
// skin[j] = world[j] * inverse(bind_world[j]), see core/rig/skinning.h). They live in a texture buffer (4 RGBA32F
// texels per joint), so any joint count fits.
//
// Shading (glTF metallic-roughness base colour, lit simply): base = part factor x vertex colour x the part's
// base colour texture, the texture stored as sRGB (GL_SRGB8_ALPHA8, so sampling and filtering happen in
// linear), lit in linear by a key light from above the camera and a hemisphere ambient, then encoded to
// sRGB in the shader (the window's framebuffer is not an sRGB one; within 0.5/255 of the exact curve).
// Alpha modes: OPAQUE ignores alpha, MASK discards below the cutoff, BLEND blends after all opaque
// triangles with depth writes off (back faces first for double-sided parts). Faces are lit on the side
// seen (some files have inconsistent winding).
//
// Culling: triangles of closed pieces of opaque parts are drawn with back faces culled
// (render/closed_surface.h): the same picture from outside, about half the triangles and fragments for the
// software renderer; open pieces of opaque parts are drawn two-sided whatever doubleSided says (a generous
// reading that also shows badly wound files whole). A part one can see through (MASK or BLEND) shows the
// inside of closed pieces through its holes, so it is culled only as glTF says: back faces of single-sided
// parts; double-sided ones are drawn two-sided.
//
// Morph targets (blend shapes, core/rig/morph_targets.h) are added to the bind-space vertices in the vertex
// shader before skinning, for any number of targets: their deltas live in a buffer texture, stored per group
// (a target covers its group's vertices only), and each frame only the list of targets with a non-zero
// weight is uploaded (render/morph_texels.h), so zero weights cost nothing and vertices outside every
// group one comparison. Normals get the weighted normal deltas and are renormalised, then skinned as
// without morphs. Meshes without morphs compile the shaders without any of it (no per-vertex cost), and
// meshes with morphs draw with those same shaders while every weight is 0.
//
// Draw calls: triangles are grouped by (texture, sampler, alpha mode, culling), not by part, so an
// untextured mesh of many colours stays at most three calls (llvmpipe shades vertices per call).
// Needs a current GL 3.3 core context for its whole life.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <glm/glm.hpp>

#include "core/common/result.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/skinned_mesh.h"
#include "render/gl_program.h"
#include "render/morph_buffers.h"

namespace tangible::render {

class SkinnedMeshRenderer {
 public:
  // `joint_count`: #J of the skeleton; every joint index in `mesh` must be below it. Texture coordinates and
  // colours must have 0 or #V rows; every part's base_color_image must be -1 or name one of mesh.images.
  static Result<SkinnedMeshRenderer> create(const SkinnedMesh& mesh, int joint_count);
  SkinnedMeshRenderer() = default;
  ~SkinnedMeshRenderer();
  SkinnedMeshRenderer(SkinnedMeshRenderer&& other) noexcept;
  SkinnedMeshRenderer& operator=(SkinnedMeshRenderer&& other) noexcept;

  // #J skinning matrices (world frame). Sizes other than #J are ignored with an error.
  Status set_skin(const Matrix4dVector& skin);
  // #M morph weights in channel order (core/rig/morph_targets.h; any real, as glTF allows), or empty: every
  // channel at its default. Other sizes are ignored with an error. The defaults hold until the first call.
  Status set_weights(const std::vector<float>& weights);

  // Draws into the bound framebuffer with depth test. `opacity` < 1 draws the whole mesh see-through
  // (blended, two-sided). Blending is switched on only for the draws that blend (with the blend function
  // the caller set: SceneRenderer's SRC_ALPHA, ONE_MINUS_SRC_ALPHA) and left as it was found.
  void draw(const glm::mat4& view, const glm::mat4& projection, const glm::vec3& eye,
            float opacity = 1.0f) const;

  // Runs the same vertex morphing and skinning as draw() through transform feedback and reads the result
  // back: #V x 3 world positions and unit normals. For tests comparing the GPU with core::morph_bind_vertices
  // then core::linear_blend_skinning.
  Status skin_on_gpu(Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                     Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& normals) const;

  int vertex_count() const { return vertex_count_; }
  int influences() const { return influences_; }  // most influences any vertex uses (1..8)
  int morph_channel_count() const { return morph_.channel_count(); }  // #M
  int active_morph_count() const { return morph_.active_count(); }    // targets with a non-zero weight now
  // Triangles whose back faces draw() culls when opaque: those of closed pieces (render/closed_surface.h).
  int culled_triangle_count() const;
  int draw_call_count() const { return static_cast<int>(draws_.size()); }  // per frame, opaque opacity
  int texture_count() const { return static_cast<int>(textures_.size()); }  // images uploaded

  // Back faces of closed pieces of opaque parts are culled when opaque (a software renderer's cost is per
  // triangle and per fragment; nothing visible is lost from outside the surface). False draws those
  // two-sided; single-sided see-through parts keep their glTF culling.
  bool cull_closed_parts = true;

 private:
  void release();
  // Programs by [morphing][variant], variant bit 0 textured, bit 1 alpha mask (discard: llvmpipe then tests
  // depth late, so only the draws that need it pay). Morphing programs exist for meshes with morphs only and
  // draw while some weight is not 0.
  std::array<std::array<GlProgram, 4>, 2> programs_;
  std::array<GlProgram, 2> feedback_programs_;
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, skin_buffer_ = 0, skin_texture_ = 0;
  GLuint feedback_vao_ = 0, feedback_vbo_ = 0;  // the mesh's own vertex order, for skin_on_gpu
  // Morph targets (all 0 / empty without): per-vertex (group, index) attributes in draw and in feedback
  // order; the deltas and the active list as buffer textures.
  GLuint morph_vbo_ = 0, feedback_morph_vbo_ = 0;
  MorphBuffers morph_;
  std::vector<GLuint> textures_, samplers_;
  int vertex_count_ = 0, joint_count_ = 0, influences_ = 0;
  struct DrawRange {
    int program = 0;        // variant, into programs_[*]
    int texture = -1;       // into textures_, -1 untextured
    int sampler = -1;       // into samplers_
    bool closed = false;    // culled only when cull_closed_parts (a closed piece of an opaque part)
    GLenum cull = GL_NONE;  // GL_BACK, GL_FRONT or GL_NONE (two-sided)
    bool blend = false;     // alpha mode BLEND: drawn after the opaque draws, depth writes off
    float alpha_cutoff = -1.0f;  // alpha mode MASK
    uint32_t first = 0, count = 0;  // into the index buffer
  };
  std::vector<DrawRange> draws_;  // opaque first, then blended, in drawing order
  std::vector<float> staging_;  // 16 floats per joint, column-major
};

}  // namespace tangible::render
