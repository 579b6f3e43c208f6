// read_primitive_look: the appearance stage of the mesh stage (internal to io/; see gltf_primitive.h for
// the stages): the TEXCOORD_n set that the primitive's material's base colour texture reads and COLOR_0.
// A texture whose coordinate set the primitive lacks is a warning (the part then shows no texture), like
// every other unusable texture; malformed accessors are errors, as for any attribute.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/gltf_material.h"
#include "io/gltf_primitive.h"

namespace tangible::io {

struct PrimitiveLook {
  std::vector<Eigen::Vector2f> texcoords;  // #vertices (u, v), or empty: no texture on this primitive
  std::vector<Eigen::Vector4f> colors;     // #vertices linear RGBA, or empty: no COLOR_0
};

// `material`: the look the primitive's part gets; its base_color_image is set to -1 when the primitive
// has no TEXCOORD_<material.texcoord_set> (with a line in `warnings`).
Status read_primitive_look(const PrimitiveSource& src, GltfMaterial& material, std::vector<std::string>& warnings,
                           PrimitiveLook& out);

}  // namespace tangible::io
