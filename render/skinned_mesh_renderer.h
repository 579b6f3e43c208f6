// SkinnedMeshRenderer: draws a core::SkinnedMesh with linear-blend skinning on the GPU.
//
// The mesh is uploaded once (positions and normals in world bind space, up to kMaxInfluences joint
// indices and weights per vertex); each frame only the #J skinning matrices change (world frame,
// skin[j] = world[j] * inverse(bind_world[j]), see core/rig/skinning.h). They live in a texture buffer (4 RGBA32F
// texels per joint), so any joint count fits. Shading: the part's base colour, a key light from above the
// camera and a hemisphere ambient, lit on both sides (some files have inconsistent winding). Triangles of
// closed pieces are drawn with back faces culled when opaque (render/closed_surface.h): the same picture
// from outside, about half the triangles and fragments for the software renderer.
// Needs a current GL 3.3 core context for its whole life.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <glm/glm.hpp>

#include "core/rig/forward_kinematics.h"
#include "core/common/result.h"
#include "core/rig/skinned_mesh.h"
#include "render/gl_program.h"

namespace tangible::render {

class SkinnedMeshRenderer {
 public:
  // `joint_count`: #J of the skeleton; every joint index in `mesh` must be below it.
  static Result<SkinnedMeshRenderer> create(const SkinnedMesh& mesh, int joint_count);
  SkinnedMeshRenderer() = default;
  ~SkinnedMeshRenderer();
  SkinnedMeshRenderer(SkinnedMeshRenderer&& other) noexcept;
  SkinnedMeshRenderer& operator=(SkinnedMeshRenderer&& other) noexcept;

  // #J skinning matrices (world frame). Sizes other than #J are ignored with an error.
  Status set_skin(const Matrix4dVector& skin);

  // Draws into the bound framebuffer with depth test; `opacity` < 1 needs blending enabled by the caller.
  void draw(const glm::mat4& view, const glm::mat4& projection, const glm::vec3& eye,
            float opacity = 1.0f) const;

  // Runs the same vertex skinning as draw() through transform feedback and reads the result back:
  // #V x 3 world positions and unit normals. For tests comparing the GPU with core::linear_blend_skinning.
  Status skin_on_gpu(Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                     Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& normals) const;

  int vertex_count() const { return vertex_count_; }
  int influences() const { return influences_; }  // most influences any vertex uses (1..8)
  // Triangles whose back faces draw() culls when opaque: those of closed pieces (render/closed_surface.h).
  int culled_triangle_count() const;

  // Back faces of closed pieces are culled when opaque (a software renderer's cost is per triangle and
  // per fragment; nothing visible is lost from outside the surface). False draws everything two-sided.
  bool cull_closed_parts = true;

 private:
  void release();
  GlProgram program_, feedback_program_;
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0, skin_buffer_ = 0, skin_texture_ = 0;
  GLuint feedback_vao_ = 0, feedback_vbo_ = 0;  // the mesh's own vertex order, for skin_on_gpu
  int vertex_count_ = 0, joint_count_ = 0, influences_ = 0;
  GLsizei index_count_ = 0;
  struct DrawRange {
    GLenum cull;  // GL_BACK, GL_FRONT or GL_NONE (two-sided)
    uint32_t first, count;  // into the index buffer
  };
  std::vector<DrawRange> draws_;
  bool opaque_ = true;  // all base colours have alpha 1
  std::vector<float> staging_;  // 16 floats per joint, column-major
};

}  // namespace tangible::render
