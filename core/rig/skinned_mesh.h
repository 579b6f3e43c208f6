// SkinnedMesh: triangles with linear-blend skinning data, in world bind space, and how they look.
//
// Vertices are stored already placed in the scene at the bind pose (world bind space), so that the
// skinning matrix of joint j in a pose is world(j) * inverse_bind_world(j) (see skinning.h). Rigid meshes
// parented to a joint are stored the same way with weight 1 on that joint.
//
// Looks follow glTF's metallic-roughness base colour: per part a linear RGBA factor, optionally times a
// texture (sRGB-encoded RGBA8, sampled through the part's sampler at the vertex texture coordinates) and
// times the vertex colours; an alpha mode and whether back faces show. Images are held decoded, as plain
// pixels (io/ decodes PNG and JPEG), so that nothing past the importer needs an image codec.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rig/morph_targets.h"

namespace tangible {

inline constexpr int kMaxInfluences = 8;  // two glTF JOINTS_n/WEIGHTS_n sets

// A decoded texture image.
struct MeshImage {
  std::string name;           // glTF image name or URI, for messages ("" when it has none)
  int width = 0, height = 0;  // pixels, both > 0
  // 4 * width * height bytes: RGB sRGB-encoded, alpha linear (glTF's convention for base colour); rows top
  // to bottom, so the first row is texture coordinate v = 0 and (u, v) = (0, 0) is the top-left corner.
  std::vector<uint8_t> rgba;
};

// Texture filtering and wrapping, as glTF samplers give them (same meanings as OpenGL's).
enum class TextureFilter : uint8_t { kNearest, kLinear };
enum class TextureMipmap : uint8_t { kNone, kNearest, kLinear };  // between mip levels; kNone: level 0 only
enum class TextureWrap : uint8_t { kRepeat, kClampToEdge, kMirroredRepeat };

struct TextureSampler {  // the defaults are what a glTF texture without a sampler gets
  TextureFilter mag_filter = TextureFilter::kLinear;
  TextureFilter min_filter = TextureFilter::kLinear;
  TextureMipmap min_mipmap = TextureMipmap::kLinear;
  TextureWrap wrap_s = TextureWrap::kRepeat;  // along u
  TextureWrap wrap_t = TextureWrap::kRepeat;  // along v
  bool operator==(const TextureSampler&) const = default;
};

// glTF alphaMode: kOpaque ignores alpha; kMask keeps fragments with alpha >= alpha_cutoff, fully opaque;
// kBlend blends by alpha.
enum class AlphaMode : uint8_t { kOpaque, kMask, kBlend };

struct MeshPart {
  std::string name;             // mesh / material name, for display
  uint32_t first_index = 0;     // into SkinnedMesh::indices
  uint32_t index_count = 0;     // multiple of 3
  Eigen::Vector4f base_color = Eigen::Vector4f(0.8f, 0.8f, 0.8f, 1.0f);  // linear RGBA factor
  int base_color_image = -1;    // into SkinnedMesh::images; -1: none (base colour = factor x vertex colour)
  TextureSampler base_color_sampler{};
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;    // kMask only
  bool double_sided = false;    // false: back faces may be culled (glTF doubleSided)
};

struct SkinnedMesh {
  // #V rows each.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> positions;  // world bind space
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> normals;    // unit, world bind space
  Eigen::Matrix<uint16_t, Eigen::Dynamic, kMaxInfluences, Eigen::RowMajor> joints;  // joint indices
  Eigen::Matrix<float, Eigen::Dynamic, kMaxInfluences, Eigen::RowMajor> weights;    // sum to 1; unused = 0
  // #V rows each, or 0 rows when no vertex has any.
  // Texture coordinates of the vertex's part's base colour texture (glTF TEXCOORD_n, n = that texture's
  // texCoord), (0, 0) where the part has no texture.
  Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor> texcoords;
  // Linear RGBA vertex colours (glTF COLOR_0; alpha 1 when it has three components), multiplying the base
  // colour; (1, 1, 1, 1) where the file has none.
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors;
  std::vector<uint32_t> indices;  // triangle list, 3 per triangle, each < #V
  std::vector<MeshPart> parts;
  std::vector<MeshImage> images;  // referred to by MeshPart::base_color_image
  std::vector<MorphGroup> morphs; // blend shapes, applied to the bind-space vertices before skinning

  int vertex_count() const { return static_cast<int>(positions.rows()); }
  int triangle_count() const { return static_cast<int>(indices.size() / 3); }
  int morph_channel_count() const { return tangible::morph_channel_count(morphs); }
};

}  // namespace tangible
