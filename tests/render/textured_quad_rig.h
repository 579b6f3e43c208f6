// Small rigs built in code for the material tests of the renderer: a unit quad facing +Z with texture
// coordinates, and 2 x 2 RGBA test images. sRGB helpers to predict what the shader writes.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rig/rig.h"

namespace tangible::test {

// sRGB-encoded byte -> linear value (the exact curve, as GL's sRGB textures decode it).
inline float srgb_byte_to_linear(uint8_t c) {
  const double x = c / 255.0;
  return static_cast<float>(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
}

// One joint at the origin and a quad from (-1, -1, 0) to (1, 1, 0), counter-clockwise seen from +Z, normal
// +Z, one part. Texture coordinates: (0, 0) at the top-left corner (-1, 1), (uv_max, uv_max) at the
// bottom-right corner (1, -1), so with uv_max = 1 the image appears upright to a camera on +Z.
inline Rig make_textured_quad_rig(float uv_max = 1.0f) {
  Rig rig;
  rig.source_path = "textured-quad";
  Skeleton& s = rig.skeleton;
  s.names = {"root"};
  s.parents = {-1};
  s.gltf_nodes = {0};
  s.bind_local = {Trs{}};
  s.default_local = {Trs{}};
  s.root_parent_world = {Eigen::Matrix4d::Identity()};
  s.deforming = {1};
  SkinnedMesh& m = rig.mesh;
  m.positions.resize(4, 3);
  m.positions << -1, 1, 0, -1, -1, 0, 1, -1, 0, 1, 1, 0;  // top-left, bottom-left, bottom-right, top-right
  m.normals.resize(4, 3);
  m.normals.rowwise() = Eigen::RowVector3f(0, 0, 1);
  m.joints.setZero(4, kMaxInfluences);
  m.weights.setZero(4, kMaxInfluences);
  m.weights.col(0).setOnes();
  m.texcoords.resize(4, 2);
  m.texcoords << 0, 0, 0, uv_max, uv_max, uv_max, uv_max, 0;
  m.indices = {0, 1, 2, 0, 2, 3};
  MeshPart part;
  part.name = "quad";
  part.index_count = 6;
  part.base_color = Eigen::Vector4f(1, 1, 1, 1);
  m.parts.push_back(part);
  return rig;
}

// A 2 x 2 image, texels given row by row from the top (RGBA bytes each).
inline MeshImage make_image_2x2(const std::vector<std::array<uint8_t, 4>>& texels) {
  MeshImage im;
  im.name = "test 2x2";
  im.width = im.height = 2;
  for (const auto& t : texels) im.rgba.insert(im.rgba.end(), t.begin(), t.end());
  return im;
}

}  // namespace tangible::test
