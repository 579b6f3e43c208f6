// GlProgram: a linked GLSL program (vertex + fragment shader), owning its GL name.
#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"
#include "render/gl.h"

namespace tangible::render {

class GlProgram {
 public:
  GlProgram() = default;
  ~GlProgram();
  GlProgram(GlProgram&& other) noexcept;
  GlProgram& operator=(GlProgram&& other) noexcept;
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  // Compiles and links; `name` appears in error messages ("skinned_mesh: fragment shader: 0:12: ...").
  // `feedback_varyings`: vertex outputs captured by transform feedback (interleaved), or empty.
  static Result<GlProgram> build(const std::string& name, const std::string& vertex_source,
                                 const std::string& fragment_source,
                                 const std::vector<std::string>& feedback_varyings = {});

  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }
  void use() const { glUseProgram(id_); }

 private:
  GLuint id_ = 0;
};

// Checks glGetError; returns an error naming `what` and the GL code when one is pending.
Status check_gl(const char* what);

}  // namespace tangible::render
