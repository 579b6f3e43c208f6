#include "render/color_batch.h"

#include <cstddef>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

namespace tangible::render {

namespace {

const char* kVertex = R"(#version 330 core
uniform mat4 u_view_projection;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in float a_size;
out vec4 v_color;
out vec3 v_world;
void main() {
  v_color = a_color;
  v_world = a_position;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
  gl_PointSize = a_size;
}
)";

const char* kFragment = R"(#version 330 core
uniform bool u_points;
uniform vec3 u_fade_center;
uniform float u_fade_distance;
in vec4 v_color;
in vec3 v_world;
out vec4 frag_color;
void main() {
  vec4 c = v_color;
  if (u_points) {
    vec2 d = gl_PointCoord * 2.0 - 1.0;
    float r2 = dot(d, d);
    if (r2 > 1.0) discard;
    c.rgb *= r2 > 0.55 ? 0.35 : 1.0;  // dark rim so markers read on any background
  }
  if (u_fade_distance > 0.0) c.a *= clamp(1.0 - length(v_world - u_fade_center) / u_fade_distance, 0.0, 1.0);
  frag_color = c;
}
)";

}  // namespace

Result<ColorBatch> ColorBatch::create() {
  ColorBatch b;
  auto program = GlProgram::build("color_batch", kVertex, kFragment);
  if (!program) return Error{program.error()};
  b.program_ = std::move(*program);
  glGenVertexArrays(1, &b.vao_);
  glGenBuffers(1, &b.vbo_);
  glBindVertexArray(b.vao_);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, color)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, size)));
  glBindVertexArray(0);
  return b;
}

ColorBatch::~ColorBatch() { release(); }

void ColorBatch::release() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  vao_ = vbo_ = 0;
}

ColorBatch::ColorBatch(ColorBatch&& o) noexcept { *this = std::move(o); }

ColorBatch& ColorBatch::operator=(ColorBatch&& o) noexcept {
  if (this != &o) {
    release();
    program_ = std::move(o.program_);
    vao_ = std::exchange(o.vao_, 0);
    vbo_ = std::exchange(o.vbo_, 0);
    lines_ = std::move(o.lines_);
    triangles_ = std::move(o.triangles_);
    points_ = std::move(o.points_);
  }
  return *this;
}

void ColorBatch::clear() {
  lines_.clear();
  triangles_.clear();
  points_.clear();
}

void ColorBatch::line(const glm::vec3& a, const glm::vec3& b, const glm::vec4& color) { line(a, b, color, color); }

void ColorBatch::line(const glm::vec3& a, const glm::vec3& b, const glm::vec4& color_a, const glm::vec4& color_b) {
  lines_.push_back({a, color_a, 1.0f});
  lines_.push_back({b, color_b, 1.0f});
}

void ColorBatch::triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec4& color) {
  triangles_.push_back({a, color, 1.0f});
  triangles_.push_back({b, color, 1.0f});
  triangles_.push_back({c, color, 1.0f});
}

void ColorBatch::point(const glm::vec3& p, const glm::vec4& color, float size_pixels) {
  points_.push_back({p, color, size_pixels});
}

void ColorBatch::upload_and_draw(const std::vector<Vertex>& vertices, GLenum mode, bool points) const {
  if (vertices.empty()) return;
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
               GL_STREAM_DRAW);
  glUniform1i(program_.uniform("u_points"), points ? 1 : 0);
  glDrawArrays(mode, 0, static_cast<GLsizei>(vertices.size()));
}

void ColorBatch::draw(const glm::mat4& view_projection, const glm::vec3& fade_center, float fade_distance) const {
  if (!vao_ || empty()) return;
  program_.use();
  glUniformMatrix4fv(program_.uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
  glUniform3fv(program_.uniform("u_fade_center"), 1, glm::value_ptr(fade_center));
  glUniform1f(program_.uniform("u_fade_distance"), fade_distance);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnable(GL_PROGRAM_POINT_SIZE);
  upload_and_draw(triangles_, GL_TRIANGLES, false);
  upload_and_draw(lines_, GL_LINES, false);
  upload_and_draw(points_, GL_POINTS, true);
  glBindVertexArray(0);
}

}  // namespace tangible::render
