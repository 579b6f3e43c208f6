#include "render/gl_program.h"

#include <cstdio>
#include <utility>

namespace tangible::render {

namespace {

Result<GLuint> compile(const std::string& name, GLenum stage, const std::string& source) {
  GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    return Error{name + ": " + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log.c_str()};
  }
  return shader;
}

}  // namespace

GlProgram::~GlProgram() {
  if (id_) glDeleteProgram(id_);
}

GlProgram::GlProgram(GlProgram&& other) noexcept : id_(std::exchange(other.id_, 0)) {}

GlProgram& GlProgram::operator=(GlProgram&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteProgram(id_);
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

Result<GlProgram> GlProgram::build(const std::string& name, const std::string& vertex_source,
                                   const std::string& fragment_source,
                                   const std::vector<std::string>& feedback_varyings) {
  auto vs = compile(name, GL_VERTEX_SHADER, vertex_source);
  if (!vs) return Error{vs.error()};
  auto fs = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  if (!fs) {
    glDeleteShader(*vs);
    return Error{fs.error()};
  }
  GlProgram program;
  program.id_ = glCreateProgram();
  glAttachShader(program.id_, *vs);
  glAttachShader(program.id_, *fs);
  if (!feedback_varyings.empty()) {
    std::vector<const char*> names;
    for (const auto& v : feedback_varyings) names.push_back(v.c_str());
    glTransformFeedbackVaryings(program.id_, static_cast<GLsizei>(names.size()), names.data(),
                                GL_INTERLEAVED_ATTRIBS);
  }
  glLinkProgram(program.id_);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(program.id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program.id_, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program.id_, length, nullptr, log.data());
    return Error{name + ": link: " + log.c_str()};
  }
  return program;
}

Status check_gl(const char* what) {
  const GLenum code = glGetError();
  if (code == GL_NO_ERROR) return {};
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%04X", code);
  while (glGetError() != GL_NO_ERROR) {
  }
  return Error{std::string(what) + ": GL error " + hex};
}

}  // namespace tangible::render
