#include "io/gltf_material.h"

#include <map>

#include <stb_image.h>

namespace tangible::io {
namespace {

TextureFilter gltf_filter(int f) {
  return f == TINYGLTF_TEXTURE_FILTER_NEAREST || f == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                 f == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR
             ? TextureFilter::kNearest
             : TextureFilter::kLinear;
}

TextureWrap gltf_wrap(int w) {
  if (w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::kClampToEdge;
  if (w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return TextureWrap::kMirroredRepeat;
  return TextureWrap::kRepeat;
}

// glTF leaves unset filters to the viewer: linear, trilinear when minifying (the look of most viewers).
TextureSampler gltf_sampler(const tinygltf::Sampler& s) {
  TextureSampler out;
  if (s.magFilter >= 0) out.mag_filter = gltf_filter(s.magFilter);
  if (s.minFilter >= 0) {
    out.min_filter = gltf_filter(s.minFilter);
    switch (s.minFilter) {
      case TINYGLTF_TEXTURE_FILTER_NEAREST:
      case TINYGLTF_TEXTURE_FILTER_LINEAR: out.min_mipmap = TextureMipmap::kNone; break;
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
      case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: out.min_mipmap = TextureMipmap::kNearest; break;
      default: out.min_mipmap = TextureMipmap::kLinear; break;
    }
  }
  out.wrap_s = gltf_wrap(s.wrapS);
  out.wrap_t = gltf_wrap(s.wrapT);
  return out;
}

std::string image_label(const tinygltf::Image& image, int index) {
  std::string label = "images/" + std::to_string(index);
  const std::string& shown = !image.name.empty() ? image.name : image.uri;
  if (!shown.empty() && shown.rfind("data:", 0) != 0) label += " \"" + shown + "\"";
  return label;
}

// Decodes images/<index> into RGBA8, or says why not.
Result<MeshImage> decode_gltf_image(const GltfDocument& doc, int index) {
  const tinygltf::Image& image = doc.model.images[index];
  const std::string label = image_label(image, index);
  if (image.image.empty()) {
    if (image.uri.rfind("data:", 0) == 0)  // tinygltf decodes only base64 data: URIs of a few types
      return Error{label + ": its data: URI (" + image.uri.substr(0, image.uri.find_first_of(",;")) +
                   ") is not a base64 PNG, JPEG, BMP or GIF"};
    if (!image.uri.empty()) return Error{label + " cannot be read (file not found or unreadable)"};
    return Error{label + " has no data"};
  }
  if (!image.as_is) return Error{label + " was decoded by the loader, not kept encoded"};  // cannot happen
  // Decoding failures name the image and its type, e.g. "images/0 (image/png) cannot be decoded: ...".
  const std::string typed = label + (image.mimeType.empty() ? "" : " (" + image.mimeType + ")");
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(image.image.data(), static_cast<int>(image.image.size()), &width, &height, &channels)) {
    const char* why = stbi_failure_reason();
    return Error{typed + " cannot be decoded: " + (why ? why : "unknown format")};
  }
  if (width > kMaxTextureSide || height > kMaxTextureSide)
    return Error{label + " is " + std::to_string(width) + " x " + std::to_string(height) + " pixels, more than " +
                 std::to_string(kMaxTextureSide) + " on a side"};
  unsigned char* pixels =
      stbi_load_from_memory(image.image.data(), static_cast<int>(image.image.size()), &width, &height, &channels, 4);
  if (!pixels) {
    const char* why = stbi_failure_reason();  // e.g. a truncated file whose header reads
    return Error{typed + " cannot be decoded: " + (why ? why : "corrupt data")};
  }
  MeshImage out;
  out.name = !image.name.empty() ? image.name : (image.uri.rfind("data:", 0) == 0 ? "" : image.uri);
  out.width = width;
  out.height = height;
  out.rgba.assign(pixels, pixels + static_cast<size_t>(width) * height * 4);
  stbi_image_free(pixels);
  return out;
}

}  // namespace

GltfMaterial default_gltf_material() { return GltfMaterial{}; }

std::vector<GltfMaterial> import_gltf_materials(const GltfDocument& doc, std::vector<MeshImage>& images,
                                                std::vector<std::string>& warnings) {
  const tinygltf::Model& m = doc.model;
  const std::string& file = doc.filename;
  std::vector<GltfMaterial> out(m.materials.size());
  std::map<int, int> decoded;  // glTF image -> index into `images`, or -1 when it could not be decoded
  for (size_t i = 0; i < m.materials.size(); ++i) {
    const tinygltf::Material& mat = m.materials[i];
    GltfMaterial& g = out[i];
    MeshPart& look = g.look;
    look.name = mat.name;
    const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) look.base_color = Eigen::Vector4f(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
    look.alpha_mode = mat.alphaMode == "MASK" ? AlphaMode::kMask
                      : mat.alphaMode == "BLEND" ? AlphaMode::kBlend
                                                 : AlphaMode::kOpaque;
    look.alpha_cutoff = static_cast<float>(mat.alphaCutoff);
    look.double_sided = mat.doubleSided;

    const tinygltf::TextureInfo& info = mat.pbrMetallicRoughness.baseColorTexture;
    if (info.index < 0) continue;
    const std::string where = file + ": materials/" + std::to_string(i) + "/pbrMetallicRoughness/baseColorTexture";
    const std::string consequence = "; the material shows its base colour factor";
    if (info.index >= static_cast<int>(m.textures.size())) {  // the schema check rules this out
      warnings.push_back(where + ": textures/" + std::to_string(info.index) + " does not exist" + consequence);
      continue;
    }
    const tinygltf::Texture& texture = m.textures[info.index];
    const std::string twhere = where + ": textures/" + std::to_string(info.index);
    if (texture.source < 0 || texture.source >= static_cast<int>(m.images.size())) {
      std::string ext;
      for (const auto& [name, value] : texture.extensions) ext += (ext.empty() ? "" : ", ") + name;
      warnings.push_back(twhere + " has no PNG or JPEG source" + (ext.empty() ? "" : " (only " + ext + ")") +
                         consequence);
      continue;
    }
    auto [it, fresh] = decoded.emplace(texture.source, -1);
    if (fresh) {
      auto image = decode_gltf_image(doc, texture.source);
      if (image) {
        it->second = static_cast<int>(images.size());
        images.push_back(std::move(*image));
      } else {
        warnings.push_back(twhere + ": " + image.error() + consequence);
      }
    }
    if (it->second < 0) continue;
    look.base_color_image = it->second;
    if (texture.sampler >= 0 && texture.sampler < static_cast<int>(m.samplers.size()))
      look.base_color_sampler = gltf_sampler(m.samplers[texture.sampler]);
    g.texcoord_set = info.texCoord;
    if (info.extensions.count("KHR_texture_transform"))
      warnings.push_back(where + ": KHR_texture_transform is not applied; the texture may look shifted");
  }
  return out;
}

bool keep_encoded_gltf_image(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                             const unsigned char* bytes, int size, void*) {
  if (bytes && size > 0) image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

}  // namespace tangible::io
