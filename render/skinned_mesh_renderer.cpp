#include "render/skinned_mesh_renderer.h"

#include <algorithm>
#include <cstddef>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "render/closed_surface.h"

namespace tangible::render {

namespace {

// Interleaved vertex: 96 bytes. Colour (part factor x vertex colour) and texture coordinates are per
// vertex, so triangles of many parts share one draw call (llvmpipe shades vertices on the calling thread,
// per draw: one call per part would repeat that work).
struct Vertex {
  float position[3];
  float normal[3];
  uint16_t joints[8];
  float weights[8];
  float color[4];  // linear RGBA
  float uv[2];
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
layout(location = 7) in vec2 a_uv;
mat4 joint_matrix(uint j) {
  int b = int(j) * 4;
  return mat4(texelFetch(u_skin, b), texelFetch(u_skin, b + 1), texelFetch(u_skin, b + 2), texelFetch(u_skin, b + 3));
}
#if MORPHS
// Layout: render/morph_texels.h. Targets are added in channel order, as core::morph_bind_vertices does.
uniform samplerBuffer u_morph_deltas;   // RGBA32F, xyz: one vertex's delta of one target
uniform isamplerBuffer u_morph_active;  // RGBA32I: #G group ranges, then (position texel, normal texel, weight)
layout(location = 8) in ivec2 a_morph;  // (group, index within the group); group -1: in no group
void morph(inout vec3 position, inout vec3 normal) {
  if (a_morph.x < 0) return;
  ivec2 range = texelFetch(u_morph_active, a_morph.x).xy;
  if (range.x == range.y) return;  // every weight of the group is 0
  vec3 n = normal;
  for (int e = range.x; e < range.y; ++e) {
    ivec4 t = texelFetch(u_morph_active, e);
    float w = intBitsToFloat(t.z);
    position += w * texelFetch(u_morph_deltas, t.x + a_morph.y).xyz;
    if (t.y >= 0) n += w * texelFetch(u_morph_deltas, t.y + a_morph.y).xyz;
  }
  float len = length(n);
  normal = len > 0.0 ? n / len : normal;
}
#endif
void skin(out vec3 position, out vec3 normal) {
  vec3 bind_position = a_position, bind_normal = a_normal;
#if MORPHS
  morph(bind_position, bind_normal);
#endif
  // Unused influences have weight 0 and joint 0, so they add nothing; SIMD shading runs all lanes anyway,
  // so there are no branches. Meshes with at most 4 influences compile without the second set.
  mat4 m = a_weights0.x * joint_matrix(a_joints0.x) + a_weights0.y * joint_matrix(a_joints0.y) +
           a_weights0.z * joint_matrix(a_joints0.z) + a_weights0.w * joint_matrix(a_joints0.w);
#if INFLUENCES > 4
  m += a_weights1.x * joint_matrix(a_joints1.x) + a_weights1.y * joint_matrix(a_joints1.y) +
       a_weights1.z * joint_matrix(a_joints1.z) + a_weights1.w * joint_matrix(a_joints1.w);
#endif
  position = (m * vec4(bind_position, 1.0)).xyz;
  // Normals go by the inverse transpose of the linear part; the cofactor matrix is that times det, so
  // after normalising only det's sign matters (cheaper than inverse()).
  mat3 a = mat3(m);
  mat3 cof = mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
  float det = dot(a[0], cof[0]);
  vec3 n = (det < 0.0 ? -1.0 : 1.0) * (cof * bind_normal);
  float len = length(n);
  normal = len > 0.0 ? n / len : bind_normal;
}
)";

const char* kDrawVertex = R"(
uniform mat4 u_view_projection;
out vec3 v_position;
out vec3 v_normal;
out vec4 v_color;
out vec2 v_uv;
void main() {
  v_color = a_color;
  v_uv = a_uv;
  skin(v_position, v_normal);
  gl_Position = u_view_projection * vec4(v_position, 1.0);
}
)";

// Preceded by "#define TEXTURED 0|1" and "#define ALPHA_MASK 0|1".
const char* kDrawFragment = R"(
uniform vec3 u_eye;
uniform vec3 u_light_dir;  // towards the light, unit
uniform float u_opacity;
uniform float u_use_alpha;  // 1: alpha from the material (BLEND); 0: opaque (OPAQUE, MASK)
#if TEXTURED
uniform sampler2D u_base_color;  // an sRGB texture: what it returns is linear
in vec2 v_uv;
#endif
#if ALPHA_MASK
uniform float u_alpha_cutoff;
#endif
in vec3 v_position;
in vec3 v_normal;
in vec4 v_color;
out vec4 frag_color;
// Linear -> sRGB: the exact toe, and above it a sum of square roots fitted to the power curve (within
// 0.41/255 of it; pow() is slow on llvmpipe, sqrt is one instruction).
vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  vec3 s1 = sqrt(c);
  vec3 s2 = sqrt(s1);
  vec3 s3 = sqrt(s2);
  return mix(12.92 * c, 0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3, step(0.0031308, c));
}
void main() {
  vec4 base = v_color;
#if TEXTURED
  base *= texture(u_base_color, v_uv);
#endif
#if ALPHA_MASK
  if (base.a < u_alpha_cutoff) discard;
#endif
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
  vec3 linear = base.rgb * (0.25 + 0.2 * hemi + 0.7 * diffuse) + vec3(spec);
  frag_color = vec4(linear_to_srgb(linear), mix(1.0, base.a, u_use_alpha) * u_opacity);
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

constexpr int kTexturedVariant = 1, kMaskVariant = 2;

std::string vertex_source(const char* main_part, int influences, bool morphs) {
  return std::string("#version 330 core\n#define INFLUENCES ") + std::to_string(influences) + "\n#define MORPHS " +
         (morphs ? "1" : "0") + "\n" + kSkinningGlsl + main_part;
}

std::string fragment_source(int variant) {
  return std::string("#version 330 core\n#define TEXTURED ") + ((variant & kTexturedVariant) ? "1" : "0") +
         "\n#define ALPHA_MASK " + ((variant & kMaskVariant) ? "1" : "0") + "\n" + kDrawFragment;
}

GLint gl_wrap(TextureWrap w) {
  switch (w) {
    case TextureWrap::kClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::kMirroredRepeat: return GL_MIRRORED_REPEAT;
    case TextureWrap::kRepeat: break;
  }
  return GL_REPEAT;
}

GLint gl_min_filter(const TextureSampler& s) {
  const bool linear = s.min_filter == TextureFilter::kLinear;
  switch (s.min_mipmap) {
    case TextureMipmap::kNone: return linear ? GL_LINEAR : GL_NEAREST;
    case TextureMipmap::kNearest: return linear ? GL_LINEAR_MIPMAP_NEAREST : GL_NEAREST_MIPMAP_NEAREST;
    case TextureMipmap::kLinear: break;
  }
  return linear ? GL_LINEAR_MIPMAP_LINEAR : GL_NEAREST_MIPMAP_LINEAR;
}

}  // namespace

Result<SkinnedMeshRenderer> SkinnedMeshRenderer::create(const SkinnedMesh& mesh, int joint_count) {
  const int nv = mesh.vertex_count();
  if (mesh.normals.rows() != nv || mesh.joints.rows() != nv || mesh.weights.rows() != nv)
    return Error{"skinned mesh renderer: positions, normals, joints and weights differ in vertex count"};
  if (mesh.texcoords.rows() != 0 && mesh.texcoords.rows() != nv)
    return Error{"skinned mesh renderer: " + std::to_string(mesh.texcoords.rows()) + " texture coordinates for " +
                 std::to_string(nv) + " vertices"};
  if (mesh.colors.rows() != 0 && mesh.colors.rows() != nv)
    return Error{"skinned mesh renderer: " + std::to_string(mesh.colors.rows()) + " vertex colours for " +
                 std::to_string(nv) + " vertices"};
  if (joint_count <= 0) return Error{"skinned mesh renderer: the skeleton has no joints"};
  for (uint32_t i : mesh.indices)
    if (i >= static_cast<uint32_t>(nv))
      return Error{"skinned mesh renderer: index " + std::to_string(i) + " reaches past " + std::to_string(nv) +
                   " vertices"};
  for (size_t k = 0; k < mesh.images.size(); ++k) {
    const MeshImage& im = mesh.images[k];
    if (im.width <= 0 || im.height <= 0 || im.rgba.size() != static_cast<size_t>(im.width) * im.height * 4)
      return Error{"skinned mesh renderer: image " + std::to_string(k) + " has " + std::to_string(im.rgba.size()) +
                   " bytes for " + std::to_string(im.width) + " x " + std::to_string(im.height) + " pixels"};
  }

  GLint max_buffer_texels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_buffer_texels);
  auto morph = pack_morph_texels(mesh, max_buffer_texels);
  if (!morph) return Error{morph.error()};
  const bool morphs = morph->channel_count() > 0;

  // Vertices, duplicated where two parts (colours, textures) share one; unused influences are zeroed.
  std::vector<Vertex> vertices;
  std::vector<int> vertex_origin;  // mesh vertex of each of `vertices`
  vertices.reserve(static_cast<size_t>(nv));
  std::vector<int> vertex_part(static_cast<size_t>(nv), -1);  // part that vertex_slot refers to
  std::vector<uint32_t> indices = mesh.indices;
  int influences = 0;
  const auto make_vertex = [&](int v, const glm::vec4& factor, bool textured, Vertex& out) -> Status {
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
    for (int c = 0; c < 4; ++c) out.color[c] = factor[c] * (mesh.colors.rows() ? mesh.colors(v, c) : 1.0f);
    for (int c = 0; c < 2; ++c) out.uv[c] = textured && mesh.texcoords.rows() ? mesh.texcoords(v, c) : 0.0f;
    return {};
  };
  std::vector<MeshPart> parts = mesh.parts;
  if (parts.empty()) parts.push_back(MeshPart{"mesh", 0, static_cast<uint32_t>(mesh.indices.size())});
  std::vector<int> vertex_slot(static_cast<size_t>(nv), -1);  // output index of (v, current part)
  std::vector<int> triangle_part(mesh.indices.size() / 3, -1);
  for (size_t p = 0; p < parts.size(); ++p) {
    const MeshPart& part = parts[p];
    if (part.first_index + static_cast<uint64_t>(part.index_count) > mesh.indices.size())
      return Error{"skinned mesh renderer: part '" + part.name + "' reaches past the index list"};
    if (part.base_color_image < -1 || part.base_color_image >= static_cast<int>(mesh.images.size()))
      return Error{"skinned mesh renderer: part '" + part.name + "' uses image " +
                   std::to_string(part.base_color_image) + " of " + std::to_string(mesh.images.size())};
    const glm::vec4 color(part.base_color[0], part.base_color[1], part.base_color[2], part.base_color[3]);
    for (uint32_t i = part.first_index; i < part.first_index + part.index_count; ++i) {
      const uint32_t v = mesh.indices[i];
      if (vertex_part[v] != static_cast<int>(p)) {
        vertex_part[v] = static_cast<int>(p);
        vertex_slot[v] = static_cast<int>(vertices.size());
        vertices.emplace_back();
        vertex_origin.push_back(static_cast<int>(v));
        if (Status st = make_vertex(static_cast<int>(v), color, part.base_color_image >= 0, vertices.back()); !st)
          return Error{st.error()};
      }
      indices[i] = static_cast<uint32_t>(vertex_slot[v]);
      triangle_part[i / 3] = static_cast<int>(p);
    }
  }

  // Textures (the images some part uses) and samplers (one per distinct sampler).
  std::vector<int> image_texture(mesh.images.size(), -1);
  std::vector<char> image_mipmaps(mesh.images.size(), 0);
  std::vector<TextureSampler> samplers;
  std::vector<int> part_sampler(parts.size(), -1);
  std::vector<int> used_images;
  for (size_t p = 0; p < parts.size(); ++p) {
    const int im = parts[p].base_color_image;
    if (im < 0 || parts[p].index_count == 0) continue;
    if (image_texture[im] < 0) {
      image_texture[im] = static_cast<int>(used_images.size());
      used_images.push_back(im);
    }
    if (parts[p].base_color_sampler.min_mipmap != TextureMipmap::kNone) image_mipmaps[im] = 1;
    auto found = std::find(samplers.begin(), samplers.end(), parts[p].base_color_sampler);
    part_sampler[p] = static_cast<int>(found - samplers.begin());
    if (found == samplers.end()) samplers.push_back(parts[p].base_color_sampler);
  }

  // Triangles grouped into draw calls by how they are drawn. Opaque draws come first; blended ones after.
  // Culling of opaque parts follows the closure of their pieces (see closed_surface.h), of see-through parts
  // their doubleSided.
  std::vector<DrawRange> draws;
  {
    const std::vector<SurfaceClosure> closure = triangle_closure(mesh.positions, mesh.indices);
    using Key = std::tuple<bool, int, int, int, float, bool, GLenum>;  // blend, program, texture, sampler,
                                                                       // cutoff, closed, cull
    std::map<Key, std::vector<uint32_t>> groups;
    for (size_t t = 0; t < triangle_part.size(); ++t) {
      const int p = triangle_part[t];
      if (p < 0) continue;  // in no part: not drawn
      const MeshPart& part = parts[p];
      const bool blend = part.alpha_mode == AlphaMode::kBlend;
      const bool mask = part.alpha_mode == AlphaMode::kMask;
      const int texture = part.base_color_image >= 0 ? image_texture[part.base_color_image] : -1;
      const int program = (texture >= 0 ? kTexturedVariant : 0) | (mask ? kMaskVariant : 0);
      bool closed = false;
      GLenum cull = GL_NONE;
      if (blend || mask) {
        cull = part.double_sided ? GL_NONE : GL_BACK;
      } else if (closure[t] != SurfaceClosure::kOpen) {
        closed = true;
        cull = closure[t] == SurfaceClosure::kOutward ? GL_BACK : GL_FRONT;
      }
      const Key key{blend, program, texture, texture >= 0 ? part_sampler[p] : -1, mask ? part.alpha_cutoff : -1.0f,
                    closed, cull};
      auto& list = groups[key];
      list.insert(list.end(), indices.begin() + 3 * t, indices.begin() + 3 * t + 3);
    }
    std::vector<uint32_t> grouped;
    grouped.reserve(indices.size());
    for (const auto& [key, list] : groups) {
      DrawRange d;
      std::tie(d.blend, d.program, d.texture, d.sampler, d.alpha_cutoff, d.closed, d.cull) = key;
      d.first = static_cast<uint32_t>(grouped.size());
      d.count = static_cast<uint32_t>(list.size());
      grouped.insert(grouped.end(), list.begin(), list.end());
      if (d.blend && d.cull == GL_NONE) {  // two-sided and blended: the far side first, then the near
        DrawRange back = d;
        back.cull = GL_FRONT;
        draws.push_back(back);
        d.cull = GL_BACK;
      }
      draws.push_back(d);
    }
    indices = std::move(grouped);
  }
  // The original vertex order is kept for transform feedback (the test compares vertex by vertex).
  std::vector<Vertex> original(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v)
    if (Status st = make_vertex(v, glm::vec4(1.0f), false, original[v]); !st) return Error{st.error()};
  const int shader_influences = influences > 4 ? 8 : 4;

  // Without morphs only the plain programs; with them both, the plain ones drawing while every weight is 0.
  SkinnedMeshRenderer r;
  for (int morphing = 0; morphing <= (morphs ? 1 : 0); ++morphing) {
    for (const DrawRange& d : draws) {
      if (r.programs_[morphing][d.program].id()) continue;
      auto program = GlProgram::build("skinned_mesh", vertex_source(kDrawVertex, shader_influences, morphing == 1),
                                      fragment_source(d.program));
      if (!program) return Error{program.error()};
      r.programs_[morphing][d.program] = std::move(*program);
    }
    auto feedback = GlProgram::build("skinned_mesh_feedback",
                                     vertex_source(kFeedbackVertex, shader_influences, morphing == 1), kFeedbackFragment,
                                     {"tf_position", "tf_normal"});
    if (!feedback) return Error{feedback.error()};
    r.feedback_programs_[morphing] = std::move(*feedback);
  }
  r.vertex_count_ = nv;
  r.joint_count_ = joint_count;
  r.influences_ = influences;
  r.draws_ = std::move(draws);
  // Morph references (group, index) per vertex, in drawing order and in the mesh's (feedback) order.
  std::vector<int32_t> draw_refs;
  if (morphs) {
    draw_refs.resize(vertices.size() * 2);
    for (size_t i = 0; i < vertices.size(); ++i)
      for (int c = 0; c < 2; ++c) draw_refs[2 * i + c] = morph->vertex_refs[2 * vertex_origin[i] + c];
  }
  const auto upload = [](GLuint& vao, GLuint& vbo, const std::vector<Vertex>& data, GLuint& ref_vbo,
                         const std::vector<int32_t>& refs) {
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
    glEnableVertexAttribArray(7);
    glVertexAttribPointer(7, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), offset(offsetof(Vertex, uv)));
    if (refs.empty()) return;  // no morphs: no attribute 8, nothing more per vertex
    glGenBuffers(1, &ref_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, ref_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(refs.size() * sizeof(int32_t)), refs.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(8);
    glVertexAttribIPointer(8, 2, GL_INT, 2 * sizeof(int32_t), nullptr);
  };
  upload(r.vao_, r.vbo_, vertices, r.morph_vbo_, draw_refs);
  glGenBuffers(1, &r.ibo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r.ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  upload(r.feedback_vao_, r.feedback_vbo_, original, r.feedback_morph_vbo_, morph->vertex_refs);
  glBindVertexArray(0);

  // Base colour textures: sRGB colour, linear alpha (glTF), rows top to bottom = v upwards from 0, which
  // is also how GL numbers texture rows, so (u, v) sample the file's pixel without any flip.
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  for (int im : used_images) {
    const MeshImage& image = mesh.images[im];
    if (image.width > max_size || image.height > max_size)
      return Error{"skinned mesh renderer: image '" + image.name + "' is " + std::to_string(image.width) + " x " +
                   std::to_string(image.height) + " pixels, more than this GL's " + std::to_string(max_size)};
    GLuint tex = 0;
    glGenTextures(1, &tex);
    r.textures_.push_back(tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 image.rgba.data());
    if (image_mipmaps[im]) glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, image_mipmaps[im] ? 1000 : 0);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  for (const TextureSampler& s : samplers) {
    GLuint sampler = 0;
    glGenSamplers(1, &sampler);
    r.samplers_.push_back(sampler);
    glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, s.mag_filter == TextureFilter::kLinear ? GL_LINEAR : GL_NEAREST);
    glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, gl_min_filter(s));
    glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, gl_wrap(s.wrap_s));
    glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, gl_wrap(s.wrap_t));
  }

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

  if (morphs) {
    auto buffers = MorphBuffers::upload(std::move(*morph));
    if (!buffers) return Error{buffers.error()};
    r.morph_ = std::move(*buffers);
  }
  if (Status s = check_gl("skinned mesh renderer: upload"); !s) return Error{s.error()};
  return r;
}

SkinnedMeshRenderer::~SkinnedMeshRenderer() { release(); }

void SkinnedMeshRenderer::release() {
  GLuint arrays[] = {vao_, feedback_vao_};
  for (GLuint a : arrays)
    if (a) glDeleteVertexArrays(1, &a);
  GLuint buffers[] = {vbo_, ibo_, skin_buffer_, feedback_vbo_, morph_vbo_, feedback_morph_vbo_};
  for (GLuint b : buffers)
    if (b) glDeleteBuffers(1, &b);
  if (skin_texture_) glDeleteTextures(1, &skin_texture_);
  if (!textures_.empty()) glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  if (!samplers_.empty()) glDeleteSamplers(static_cast<GLsizei>(samplers_.size()), samplers_.data());
  textures_.clear();
  samplers_.clear();
  vao_ = vbo_ = ibo_ = skin_buffer_ = skin_texture_ = feedback_vao_ = feedback_vbo_ = 0;
  morph_vbo_ = feedback_morph_vbo_ = 0;
  morph_ = MorphBuffers{};
}

SkinnedMeshRenderer::SkinnedMeshRenderer(SkinnedMeshRenderer&& o) noexcept { *this = std::move(o); }

SkinnedMeshRenderer& SkinnedMeshRenderer::operator=(SkinnedMeshRenderer&& o) noexcept {
  if (this != &o) {
    release();
    programs_ = std::move(o.programs_);
    feedback_programs_ = std::move(o.feedback_programs_);
    vao_ = std::exchange(o.vao_, 0);
    vbo_ = std::exchange(o.vbo_, 0);
    ibo_ = std::exchange(o.ibo_, 0);
    skin_buffer_ = std::exchange(o.skin_buffer_, 0);
    skin_texture_ = std::exchange(o.skin_texture_, 0);
    feedback_vao_ = std::exchange(o.feedback_vao_, 0);
    feedback_vbo_ = std::exchange(o.feedback_vbo_, 0);
    morph_vbo_ = std::exchange(o.morph_vbo_, 0);
    feedback_morph_vbo_ = std::exchange(o.feedback_morph_vbo_, 0);
    morph_ = std::move(o.morph_);
    textures_ = std::exchange(o.textures_, {});
    samplers_ = std::exchange(o.samplers_, {});
    vertex_count_ = o.vertex_count_;
    joint_count_ = o.joint_count_;
    influences_ = o.influences_;
    draws_ = std::move(o.draws_);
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

Status SkinnedMeshRenderer::set_weights(const std::vector<float>& weights) { return morph_.set_weights(weights); }

int SkinnedMeshRenderer::culled_triangle_count() const {
  int n = 0;
  for (const DrawRange& d : draws_)
    if (d.closed) n += static_cast<int>(d.count / 3);
  return n;
}

void SkinnedMeshRenderer::draw(const glm::mat4& view, const glm::mat4& projection, const glm::vec3& eye,
                               float opacity) const {
  if (!vao_) return;
  const glm::mat4 vp = projection * view;
  // Key light from above and behind the camera's right shoulder, in view space turned to world.
  const glm::mat3 view_to_world = glm::transpose(glm::mat3(view));
  const glm::vec3 light = glm::normalize(view_to_world * glm::vec3(0.4f, 0.8f, 0.6f));
  const bool ghost = opacity < 1.0f;  // the whole mesh see-through: blended, two-sided
  const bool blend_was_on = glIsEnabled(GL_BLEND) == GL_TRUE;
  GLboolean depth_writes = GL_TRUE;
  glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_writes);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, skin_texture_);
  glBindVertexArray(vao_);
  glFrontFace(GL_CCW);
  int current = -1;
  for (const DrawRange& d : draws_) {
    const GlProgram& program = programs_[morph_.active_count() > 0][d.program];
    if (d.program != current) {
      current = d.program;
      program.use();
      glUniformMatrix4fv(program.uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
      glUniform3fv(program.uniform("u_eye"), 1, glm::value_ptr(eye));
      glUniform3fv(program.uniform("u_light_dir"), 1, glm::value_ptr(light));
      glUniform1f(program.uniform("u_opacity"), opacity);
      glUniform1i(program.uniform("u_skin"), 0);
      glUniform1i(program.uniform("u_base_color"), 1);
      morph_.bind(program);
    }
    glUniform1f(program.uniform("u_use_alpha"), d.blend ? 1.0f : 0.0f);
    if (d.program & kMaskVariant) glUniform1f(program.uniform("u_alpha_cutoff"), d.alpha_cutoff);
    if (d.texture >= 0) {
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, textures_[d.texture]);
      glBindSampler(1, samplers_[d.sampler]);
      glActiveTexture(GL_TEXTURE0);
    }
    const GLenum cull = ghost || (d.closed && !cull_closed_parts) ? GL_NONE : d.cull;
    if (cull != GL_NONE) {
      glEnable(GL_CULL_FACE);
      glCullFace(cull);
    } else {
      glDisable(GL_CULL_FACE);
    }
    // Opaque draws without blending: the same pixels, without a read-modify-write per fragment.
    if (d.blend || ghost) glEnable(GL_BLEND);
    else glDisable(GL_BLEND);
    glDepthMask(d.blend ? GL_FALSE : depth_writes);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(d.count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(static_cast<uintptr_t>(d.first) * sizeof(uint32_t)));
  }
  glDisable(GL_CULL_FACE);
  glDepthMask(depth_writes);
  if (blend_was_on) glEnable(GL_BLEND);
  else glDisable(GL_BLEND);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindSampler(1, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
  morph_.unbind();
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
  const GlProgram& feedback_program = feedback_programs_[morph_.active_count() > 0];
  feedback_program.use();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, skin_texture_);
  glUniform1i(feedback_program.uniform("u_skin"), 0);
  morph_.bind(feedback_program);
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
  morph_.unbind();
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
