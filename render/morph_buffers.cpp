#include "render/morph_buffers.h"

#include <utility>

namespace tangible::render {

namespace {

void buffer_texture(GLuint& buffer, GLuint& texture, GLenum format, GLsizeiptr bytes, const void* data,
                    GLenum usage) {
  glGenBuffers(1, &buffer);
  glGenTextures(1, &texture);
  glBindBuffer(GL_TEXTURE_BUFFER, buffer);
  glBufferData(GL_TEXTURE_BUFFER, bytes, data, usage);
  glBindTexture(GL_TEXTURE_BUFFER, texture);
  glTexBuffer(GL_TEXTURE_BUFFER, format, buffer);
}

}  // namespace

Result<MorphBuffers> MorphBuffers::upload(MorphTexels layout) {
  MorphBuffers m;
  if (layout.channel_count() == 0) return m;
  // A group without deltas (no vertices) still needs a non-empty buffer to make a complete texture.
  const std::vector<float> none(4, 0.0f);
  const std::vector<float>& deltas = layout.deltas.empty() ? none : layout.deltas;
  buffer_texture(m.delta_buffer_, m.delta_texture_, GL_RGBA32F, static_cast<GLsizeiptr>(deltas.size() * sizeof(float)),
                 deltas.data(), GL_STATIC_DRAW);
  // Room for every group's range and every target: the list never outgrows it.
  const size_t active_texels = static_cast<size_t>(layout.group_count() + layout.channel_count());
  buffer_texture(m.active_buffer_, m.active_texture_, GL_RGBA32I,
                 static_cast<GLsizeiptr>(active_texels * 4 * sizeof(int32_t)), nullptr, GL_DYNAMIC_DRAW);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  layout.deltas = {};  // on the GPU now
  layout.vertex_refs = {};
  m.layout_ = std::move(layout);
  if (Status s = m.set_weights({}); !s) return Error{s.error()};
  return m;
}

void MorphBuffers::release() {
  for (GLuint b : {delta_buffer_, active_buffer_})
    if (b) glDeleteBuffers(1, &b);
  for (GLuint t : {delta_texture_, active_texture_})
    if (t) glDeleteTextures(1, &t);
  delta_buffer_ = delta_texture_ = active_buffer_ = active_texture_ = 0;
}

MorphBuffers& MorphBuffers::operator=(MorphBuffers&& o) noexcept {
  if (this != &o) {
    release();
    delta_buffer_ = std::exchange(o.delta_buffer_, 0);
    delta_texture_ = std::exchange(o.delta_texture_, 0);
    active_buffer_ = std::exchange(o.active_buffer_, 0);
    active_texture_ = std::exchange(o.active_texture_, 0);
    layout_ = std::exchange(o.layout_, {});
    staging_ = std::move(o.staging_);
    active_ = std::exchange(o.active_, 0);
  }
  return *this;
}

Status MorphBuffers::set_weights(const std::vector<float>& weights) {
  if (layout_.channel_count() == 0) {
    if (weights.empty()) return {};
    return Error{"skinned mesh renderer: " + std::to_string(weights.size()) +
                 " morph weights for a mesh without morph targets"};
  }
  if (Status s = active_morph_texels(layout_, weights, staging_); !s) return s;
  active_ = static_cast<int>(staging_.size() / 4) - layout_.group_count();
  glBindBuffer(GL_TEXTURE_BUFFER, active_buffer_);
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(staging_.size() * sizeof(int32_t)), staging_.data());
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  return {};
}

void MorphBuffers::bind(const GlProgram& program) const {
  if (!delta_texture_ || active_ == 0) return;
  glUniform1i(program.uniform("u_morph_deltas"), 2);
  glUniform1i(program.uniform("u_morph_active"), 3);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_BUFFER, delta_texture_);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_BUFFER, active_texture_);
  glActiveTexture(GL_TEXTURE0);
}

void MorphBuffers::unbind() const {
  if (!delta_texture_) return;
  for (GLenum unit : {GL_TEXTURE2, GL_TEXTURE3}) {
    glActiveTexture(unit);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
  }
  glActiveTexture(GL_TEXTURE0);
}

}  // namespace tangible::render
