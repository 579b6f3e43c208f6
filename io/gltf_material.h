// import_gltf_materials: the material stage of the importer (internal to io/). Turns each glTF material
// into the look of a mesh part: the metallic-roughness base colour (baseColorFactor, baseColorTexture with
// its sampler and texCoord set), alphaMode with alphaCutoff, and doubleSided. The images that base colour
// textures use are decoded here (PNG, JPEG and whatever else stb_image reads; embedded in a GLB buffer
// view, in a data: URI or in an external file next to the glTF) into RGBA8 pixels, once per image.
// Nothing here fails a load: a texture that cannot be used (image missing, undecodable, too large, in a
// format Tangible does not read) becomes a warning, and its material shows its factor alone.
#pragma once

#include <string>
#include <vector>

#include "core/rig/skinned_mesh.h"
#include "io/gltf_document.h"

namespace tangible::io {

struct GltfMaterial {
  // The appearance fields of MeshPart that a primitive with this material gets: name (the material's
  // name, "" when it has none), base_color, base_color_image (into the images given to
  // import_gltf_materials), base_color_sampler, alpha_mode, alpha_cutoff, double_sided. first_index and
  // index_count are unused.
  MeshPart look;
  int texcoord_set = -1;  // n of the TEXCOORD_n attribute the base colour texture reads; -1: no texture
};

// Images larger than this (pixels, either side) are left out with a warning (a 16k texture is 1 GiB of
// RGBA8 with mipmaps; no character needs it to be recognisable).
inline constexpr int kMaxTextureSide = 8192;

// One GltfMaterial per element of the file's `materials` array. Appends the decoded images to `images`
// and one line per problem to `warnings` ("<file>: materials/2/pbrMetallicRoughness/baseColorTexture:
// images/0 \"skin.png\" cannot be read (file not found); the material shows its base colour factor").
std::vector<GltfMaterial> import_gltf_materials(const GltfDocument& doc, std::vector<MeshImage>& images,
                                                std::vector<std::string>& warnings);

// The look of a primitive without a material (a neutral grey, opaque, single-sided).
GltfMaterial default_gltf_material();

// tinygltf's image callback used by load_gltf_document: keeps the encoded bytes in image->image (with
// image->as_is = true) instead of decoding, so that loading never decodes or fails on an image and only
// the images a base colour texture uses are decoded, here, when the mesh is wanted.
bool keep_encoded_gltf_image(tinygltf::Image* image, int image_index, std::string* err, std::string* warn,
                             int req_width, int req_height, const unsigned char* bytes, int size, void* user_data);

}  // namespace tangible::io
