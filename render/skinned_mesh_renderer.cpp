#include "render/skinned_mesh_renderer.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "render/closed_surface.h"

namespace tangible::render {

namespace {

// Interleaved vertex: 96 bytes. The colour is per vertex so the whole mesh is one draw call (llvmpipe
// shades vertices on the calling thread, per draw: one call per part would repeat that work).
struct Vertex {
  float position[3];
  float normal[3];
  uint16_t joints[8];
  float weights[8];
  float color[4];
};

// The skinning shared by drawing and transform feedback (kept identical so the test checks the real thing).
const char* kSkinningGlsl = R"(
uniform samplerBuffer u_skin;  // 4 texels (matrix columns) per joint
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec4 a_joints0;
layout(location = 3) in uvec4 a_joints1;
layout(location = 4) in vec4 a_weights0;
layout(location = 5) in vec4 a_weights1;
layout(location = 6) in vec4 a_color;
mat4 joint_matrix(uint j) {
  int b = int(j) * 4;
  return mat4(texelFetch(u_skin, b), texelFetch(u_skin, b + 1), texelFetch(u_skin, b + 2), texelFetch(u_skin, b + 3));
}
void skin(out vec3 position, out vec3 normal) {
  // Unused influences have weight 0 and joint 0, so they add nothing; SIMD shading runs all lanes anyway,
  // so there are no branches. Meshes with at most 4 influences compile without the second set.
  mat4 m = a_weights0.x * joint_matrix(a_joints0.x) + a_weights0.y * joint_matrix(a_joints0.y) +
           a_weights0.z * joint_matrix(a_joints0.z) + a_weights0.w * joint_matrix(a_joints0.w);
#if INFLUENCES > 4
  m += a_weights1.x * joint_matrix(a_joints1.x) + a_weights1.y * joint_matrix(a_joints1.y) +
       a_weights1.z * joint_matrix(a_joints1.z) + a_weights1.w * joint_matrix(a_joints1.w);
#endif
  position = (m * vec4(a_position, 1.0)).xyz;
  // Normals go by the inverse transpose of the linear part; the cofactor matrix is that times det, so
  // after normalising only det's sign matters (cheaper than inverse()).
  mat3 a = mat3(m);
  mat3 cof = mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
  float det = dot(a[0], cof[0]);
  vec3 n = (det < 0.0 ? -1.0 : 1.0) * (cof * a_normal);
  float len = length(n);
  normal = len > 0.0 ? n / len : a_normal;
}
)";

const char* kDrawVertex = R"(
uniform mat4 u_view_projection;
out vec3 v_position;
out vec3 v_normal;
out vec4 v_color;
void main() {
  v_color = a_color;
  skin(v_position, v_normal);
  gl_Position = u_view_projection * vec4(v_position, 1.0);
}
)";

const char* kDrawFragment = R"(#version 330 core
uniform vec3 u_eye;
uniform vec3 u_light_dir;  // towards the light, unit
uniform float u_opacity;
in vec3 v_position;
in vec3 v_normal;
in vec4 v_color;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_position);
  if (dot(n, v) < 0.0) n = -n;  // winding may be inconsistent: light the side we see
  float diffuse = max(dot(n, u_light_dir), 0.0);
  float hemi = 0.5 + 0.5 * n.y;
  vec3 h = normalize(u_light_dir + v);
  float s2 = max(dot(n, h), 0.0);
  s2 *= s2; s2 *= s2; s2 *= s2; s2 *= s2; s2 *= s2;  // ^32 by squaring: pow() is slow on llvmpipe
  float spec = s2 * 0.15;
  vec3 base = v_color.rgb;
  vec3 linear = base * (0.25 + 0.2 * hemi + 0.7 * diffuse) + vec3(spec);
  frag_color = vec4(sqrt(linear), v_color.a * u_opacity);  // linear -> display, gamma 2 (cheap)
}
)";

const char* kFeedbackVertex = R"(
out vec3 tf_position;
out vec3 tf_normal;
void main() {
  skin(tf_position, tf_normal);
  gl_Position = vec4(0.0);
}
)";

const char* kFeedbackFragment = R"(#version 330 core
out vec4 frag_color;
void main() { frag_color = vec4(1.0); }
)";

std::string vertex_source(const char* main_part, int influences) {
  return std::string("#version 330 core\n#define INFLUENCES ") + std::to_string(influences) + "\n" + kSkinningGlsl +
         main_part;
}

}  // namespace

Result<SkinnedMeshRenderer> SkinnedMeshRenderer::create(const SkinnedMesh& mesh, int joint_count) {
  const int nv = mesh.vertex_count();
  if (mesh.normals.rows() != nv || mesh.joints.rows() != nv || mesh.weights.rows() != nv)
    return Error{"skinned mesh renderer: positions, normals, joints and weights differ in vertex count"};
  if (joint_count <= 0) return Error{"skinned mesh renderer: the skeleton has no joints"};
  for (uint32_t i : mesh.indices)
    if (i >= static_cast<uint32_t>(nv))
      return Error{"skinned mesh renderer: index " + std::to_string(i) + " reaches past " + std::to_string(nv) +
                   " vertices"};

  // Vertices, duplicated where two parts (colours) share one; unused influences are zeroed.
  std::vector<Vertex> vertices;
  vertices.reserve(static_cast<size_t>(nv));
  std::vector<int> vertex_part(static_cast<size_t>(nv), -1);  // part that vertex_slot refers to
  std::vector<uint32_t> indices = mesh.indices;
  int influences = 0;
  const auto make_vertex = [&](int v, const glm::vec4& color, Vertex& out) -> Status {
    for (int c = 0; c < 3; ++c) {
      out.position[c] = mesh.positions(v, c);
      out.normal[c] = mesh.normals(v, c);
    }
    for (int k = 0; k < kMaxInfluences; ++k) {
      const bool used = mesh.weights(v, k) != 0.0f;
      if (used && mesh.joints(v, k) >= joint_count)
        return Error{"skinned mesh renderer: vertex " + std::to_string(v) + " uses joint " +
                     std::to_string(mesh.joints(v, k)) + " of " + std::to_string(joint_count)};
      out.joints[k] = used ? mesh.joints(v, k) : 0;
      out.weights[k] = used ? mesh.weights(v, k) : 0.0f;
      if (used) influences = std::max(influences, k + 1);
    }
    for (int c = 0; c < 4; ++c) out.color[c] = color[c];
    return {};
  };
  std::vector<MeshPart> parts = mesh.parts;
  if (parts.empty()) parts.push_back(MeshPart{"mesh", 0, static_cast<uint32_t>(mesh.indices.size())});
  std::vector<int> vertex_slot(static_cast<size_t>(nv), -1);  // output index of (v, current part)
  std::vector<DrawRange> draws;
  bool opaque = true;  // every part's alpha is 1
  for (size_t p = 0; p < parts.size(); ++p) {
    const MeshPart& part = parts[p];
    if (part.first_index + static_cast<uint64_t>(part.index_count) > mesh.indices.size())
      return Error{"skinned mesh renderer: part '" + part.name + "' reaches past the index list"};
    const glm::vec4 color(part.base_color[0], part.base_color[1], part.base_color[2], part.base_color[3]);
    if (color.a < 1.0f) opaque = false;
    for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i) {
      const uint32_t v = mesh.indices[i];
      if (vertex_part[v] != static_cast<int>(p)) {
        vertex_part[v] = static_cast<int>(p);
        vertex_slot[v] = static_cast<int>(vertices.size());
        vertices.emplace_back();
        if (Status st = make_vertex(static_cast<int>(v), color, vertices.back()); !st) return Error{st.error()};
      }
      indices[i] = static_cast<uint32_t>(vertex_slot[v]);
    }
  }
  // Triangles grouped by how they may be culled (closed pieces lose nothing, see closed_surface.h), so the
  // whole mesh stays at most three draw calls. Colours are per vertex, so regrouping across parts is free.
  {
    const std::vector<SurfaceClosure> closure = triangle_closure(mesh.positions, mesh.indices);
    std::vector<uint32_t> grouped;
    grouped.reserve(indices.size());
    const std::pair<SurfaceClosure, GLenum> kinds[] = {
        {SurfaceClosure::kOutward, GL_BACK}, {SurfaceClosure::kInward, GL_FRONT}, {SurfaceClosure::kOpen, GL_NONE}};
    for (const auto& [kind, cull] : kinds) {
      const auto first = static_cast<uint32_t>(grouped.size());
      for (size_t t = 0; t < closure.size(); ++t)
        if (closure[t] == kind) grouped.insert(grouped.end(), indices.begin() + 3 * t, indices.begin() + 3 * t + 3);
      const auto count = static_cast<uint32_t>(grouped.size()) - first;
      if (count > 0) draws.push_back(DrawRange{cull, first, count});
    }
    indices = std::move(grouped);
  }
  // The original vertex order is kept for transform feedback (the test compares vertex by vertex).
  std::vector<Vertex> original(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v)
    if (Status st = make_vertex(v, glm::vec4(1.0f), original[v]); !st) return Error{st.error()};
  const int shader_influences = influences > 4 ? 8 : 4;

  SkinnedMeshRenderer r;
  auto program = GlProgram::build("skinned_mesh", vertex_source(kDrawVertex, shader_influences), kDrawFragment);
  if (!program) return Error{program.error()};
  r.program_ = std::move(*program);
  auto feedback = GlProgram::build("skinned_mesh_feedback", vertex_source(kFeedbackVertex, shader_influences),
                                   kFeedbackFragment, {"tf_position", "tf_normal"});
  if (!feedback) return Error{feedback.error()};
  r.feedback_program_ = std::move(*feedback);
  r.vertex_count_ = nv;
  r.joint_count_ = joint_count;
  r.index_count_ = static_cast<GLsizei>(indices.size());
  r.influences_ = influences;
  r.draws_ = std::move(draws);
  r.opaque_ = opaque;
  const auto upload = [](GLuint& vao, GLuint& vbo, const std::vector<Vertex>& data) {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(Vertex)), data.data(), GL_STATIC_DRAW);
    const auto offset = [](size_t o) { return reinterpret_cast<const void*>(o); };
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), offset(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), offset(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribIPointer(2, 4, GL_UNSIGNED_SHORT, sizeof(Vertex), offset(offsetof(Vertex, joints)));
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, sizeof(Vertex), offset(offsetof(Vertex, joints) + 8));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), offset(offsetof(Vertex, weights)));
    glEnableVertexAttribArray(5);
    glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), offset(offsetof(Vertex, weights) + 16));
    glEnableVertexAttribArray(6);
    glVertexAttribPointer(6, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), offset(offsetof(Vertex, color)));
  };
  upload(r.vao_, r.vbo_, vertices);
  glGenBuffers(1, &r.ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r.ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  upload(r.feedback_vao_, r.feedback_vbo_, original);
  glBindVertexArray(0);

  glGenBuffers(1, &r.skin_buffer_);
  glGenTextures(1, &r.skin_texture_);
  r.staging_.assign(static_cast<size_t>(joint_count) * 16, 0.0f);
  for (int j = 0; j < joint_count; ++j)
    for (int c = 0; c < 4; ++c) r.staging_[16 * j + 5 * c] = 1.0f;  // identity until set_skin
  glBindBuffer(GL_TEXTURE_BUFFER, r.skin_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(r.staging_.size() * sizeof(float)), r.staging_.data(),
               GL_DYNAMIC_DRAW);
  glBindTexture(GL_TEXTURE_BUFFER, r.skin_texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, r.skin_buffer_);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  if (Status s = check_gl("skinned mesh renderer: upload"); !s) return Error{s.error()};
  return r;
}

SkinnedMeshRenderer::~SkinnedMeshRenderer() { release(); }

void SkinnedMeshRenderer::release() {
  GLuint arrays[] = {vao_, feedback_vao_};
  for (GLuint a : arrays)
    if (a) glDeleteVertexArrays(1, &a);
  GLuint buffers[] = {vbo_, ibo_, skin_buffer_, feedback_vbo_};
  for (GLuint b : buffers)
    if (b) glDeleteBuffers(1, &b);
  if (skin_texture_) glDeleteTextures(1, &skin_texture_);
  vao_ = vbo_ = ibo_ = skin_buffer_ = skin_texture_ = feedback_vao_ = feedback_vbo_ = 0;
}

SkinnedMeshRenderer::SkinnedMeshRenderer(SkinnedMeshRenderer&& o) noexcept { *this = std::move(o); }

SkinnedMeshRenderer& SkinnedMeshRenderer::operator=(SkinnedMeshRenderer&& o) noexcept {
  if (this != &o) {
    release();
    program_ = std::move(o.program_);
    feedback_program_ = std::move(o.feedback_program_);
    vao_ = std::exchange(o.vao_, 0);
    vbo_ = std::exchange(o.vbo_, 0);
    ibo_ = std::exchange(o.ibo_, 0);
    skin_buffer_ = std::exchange(o.skin_buffer_, 0);
    skin_texture_ = std::exchange(o.skin_texture_, 0);
    feedback_vao_ = std::exchange(o.feedback_vao_, 0);
    feedback_vbo_ = std::exchange(o.feedback_vbo_, 0);
    vertex_count_ = o.vertex_count_;
    joint_count_ = o.joint_count_;
    index_count_ = o.index_count_;
    influences_ = o.influences_;
    draws_ = std::move(o.draws_);
    opaque_ = o.opaque_;
    cull_closed_parts = o.cull_closed_parts;
    staging_ = std::move(o.staging_);
  }
  return *this;
}

Status SkinnedMeshRenderer::set_skin(const Matrix4dVector& skin) {
  if (static_cast<int>(skin.size()) != joint_count_)
    return Error{"skinned mesh renderer: " + std::to_string(skin.size()) + " skinning matrices for " +
                 std::to_string(joint_count_) + " joints"};
  for (int j = 0; j < joint_count_; ++j)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) staging_[16 * j + 4 * c + r] = static_cast<float>(skin[j](r, c));
  glBindBuffer(GL_TEXTURE_BUFFER, skin_buffer_);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(staging_.size() * sizeof(float)), staging_.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  return {};
}

int SkinnedMeshRenderer::culled_triangle_count() const {
  int n = 0;
  for (const DrawRange& d : draws_)
    if (d.cull != GL_NONE) n += static_cast<int>(d.count / 3);
  return n;
}

void SkinnedMeshRenderer::draw(const glm::mat4& view, const glm::mat4& projection, const glm::vec3& eye,
                               float opacity) const {
  if (!vao_) return;
  program_.use();
  const glm::mat4 vp = projection * view;
  glUniformMatrix4fv(program_.uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniform3fv(program_.uniform("u_eye"), 1, glm::value_ptr(eye));
  // Key light from above and behind the camera's right shoulder, in view space turned to world.
  const glm::mat3 view_to_world = glm::transpose(glm::mat3(view));
  const glm::vec3 light = glm::normalize(view_to_world * glm::vec3(0.4f, 0.8f, 0.6f));
  glUniform3fv(program_.uniform("u_light_dir"), 1, glm::value_ptr(light));
  glUniform1f(program_.uniform("u_opacity"), opacity);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, skin_texture_);
  glUniform1i(program_.uniform("u_skin"), 0);
  glBindVertexArray(vao_);
  // Culling only when opaque: a see-through mesh shows its far side too. Opaque, blending would give the
  // source colour exactly, at a read-modify-write per fragment: it is switched off for the draw.
  const bool cull = cull_closed_parts && opacity >= 1.0f;
  const bool blend_was_on = glIsEnabled(GL_BLEND) == GL_TRUE;
  if (opaque_ && opacity >= 1.0f) glDisable(GL_BLEND);
  glFrontFace(GL_CCW);
  for (const DrawRange& d : draws_) {
    if (cull && d.cull != GL_NONE) {
      glEnable(GL_CULL_FACE);
      glCullFace(d.cull);
    } else {
      glDisable(GL_CULL_FACE);
    }
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(d.count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<uintptr_t>(d.first) * sizeof(uint32_t)));
  }
  glDisable(GL_CULL_FACE);
  if (blend_was_on) glEnable(GL_BLEND);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
}

Status SkinnedMeshRenderer::skin_on_gpu(Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                                        Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& normals) const {
  if (!vao_) return Error{"skinned mesh renderer: nothing uploaded"};
  // Even with rasterizer discard a draw needs a complete framebuffer; surfaceless contexts have none.
  GLint previous_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_fbo);
  GLuint scratch_fbo = 0, scratch_rb = 0;
  if (glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    glGenFramebuffers(1, &scratch_fbo);
    glGenRenderbuffers(1, &scratch_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, scratch_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 1, 1);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scratch_fbo);
    glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, scratch_rb);
  }
  GLuint out = 0;
  glGenBuffers(1, &out);
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, out);
  glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(vertex_count_) * 6 * sizeof(float), nullptr,
               GL_STATIC_READ);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, out);
  feedback_program_.use();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, skin_texture_);
  glUniform1i(feedback_program_.uniform("u_skin"), 0);
  glBindVertexArray(feedback_vao_);
  glEnable(GL_RASTERIZER_DISCARD);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, vertex_count_);
  glEndTransformFeedback();
  glDisable(GL_RASTERIZER_DISCARD);
  glBindVertexArray(0);
  std::vector<float> data(static_cast<size_t>(vertex_count_) * 6);
  glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, static_cast<GLsizeiptr>(data.size() * sizeof(float)),
                     data.data());
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glDeleteBuffers(1, &out);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  if (scratch_fbo) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(previous_fbo));
    glDeleteFramebuffers(1, &scratch_fbo);
    glDeleteRenderbuffers(1, &scratch_rb);
  }
  if (Status s = check_gl("skinned mesh renderer: transform feedback"); !s) return s;
  positions.resize(vertex_count_, 3);
  normals.resize(vertex_count_, 3);
  for (int v = 0; v < vertex_count_; ++v)
    for (int c = 0; c < 3; ++c) {
      positions(v, c) = data[6 * v + c];
      normals(v, c) = data[6 * v + 3 + c];
    }
  return {};
}

}  // namespace tangible::render
