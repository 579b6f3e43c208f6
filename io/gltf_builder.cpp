#include "io/gltf_builder.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace tangible::io {
namespace {

using nlohmann::json;

const char* gltf_type_name(int width) {
  switch (width) {
    case 1:
      return "SCALAR";
    case 2:
      return "VEC2";
    case 3:
      return "VEC3";
    case 4:
      return "VEC4";
    default:
      return "MAT4";
  }
}

void pad_to_4(std::vector<uint8_t>& bin) {
  while (bin.size() % 4 != 0) bin.push_back(0);
}

std::string image_mime_from_bytes(const std::vector<unsigned char>& b) {
  if (b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8) return "image/jpeg";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return "image/webp";
  if (b.size() >= 12 && b[0] == 0xAB && b[1] == 'K' && b[2] == 'T' && b[3] == 'X') return "image/ktx2";
  return "";
}

}  // namespace

int GltfBuilder::add_view(const void* data, size_t bytes, int target) {
  pad_to_4(bin);
  json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
  if (target != 0) view["target"] = target;
  const auto* p = static_cast<const uint8_t*>(data);
  bin.insert(bin.end(), p, p + bytes);
  json& views = doc["bufferViews"];
  views.push_back(view);
  return static_cast<int>(views.size()) - 1;
}

int GltfBuilder::add_accessor(int view, int component_type, size_t count, int width) {
  json& accessors = doc["accessors"];
  accessors.push_back({{"bufferView", view},
                       {"componentType", component_type},
                       {"count", count},
                       {"type", gltf_type_name(width)}});
  return static_cast<int>(accessors.size()) - 1;
}

int GltfBuilder::add_float_accessor(const std::vector<float>& values, int width, int target, bool min_max) {
  const size_t count = values.size() / width;
  const int index =
      add_accessor(add_view(values.data(), values.size() * sizeof(float), target), kGltfFloat, count, width);
  if (min_max && count > 0) {
    std::vector<float> lo(values.begin(), values.begin() + width), hi = lo;
    for (size_t i = 0; i < count; ++i)
      for (int c = 0; c < width; ++c) {
        lo[c] = std::min(lo[c], values[i * width + c]);
        hi[c] = std::max(hi[c], values[i * width + c]);
      }
    json& acc = doc["accessors"][index];
    acc["min"] = json::array();
    acc["max"] = json::array();
    for (int c = 0; c < width; ++c) {
      acc["min"].push_back(static_cast<double>(lo[c]));
      acc["max"].push_back(static_cast<double>(hi[c]));
    }
  }
  return index;
}

Result<GltfBuilder> gltf_builder_from_document(const GltfDocument& source) {
  const std::string& file = source.filename;
  const tinygltf::Model& model = source.model;
  GltfBuilder out;
  out.doc = source.json;
  json& doc = out.doc;
  // Buffers, one after the other (each 4-byte aligned), cut to their byteLength.
  std::vector<size_t> offset;
  if (doc.contains("buffers")) {
    for (size_t b = 0; b < doc["buffers"].size(); ++b) {
      const json& buffer = doc["buffers"][b];
      const size_t length = buffer["byteLength"].get<size_t>();
      const size_t have = b < model.buffers.size() ? std::min(length, model.buffers[b].data.size()) : 0;
      // An EXT_meshopt_compression fallback buffer has no data (readers decode the compressed views).
      const bool fallback = buffer.contains("extensions") &&
                            buffer["extensions"].contains("EXT_meshopt_compression") &&
                            buffer["extensions"]["EXT_meshopt_compression"].value("fallback", false);
      if (have < length && !fallback)
        return Error{file + ": buffers/" + std::to_string(b) + ": its data could not be read"};
      pad_to_4(out.bin);
      offset.push_back(out.bin.size());
      out.bin.insert(out.bin.end(), model.buffers[b].data.begin(), model.buffers[b].data.begin() + have);
      out.bin.resize(offset.back() + length, 0);
    }
    doc.erase("buffers");
  }
  if (doc.contains("bufferViews"))
    for (json& view : doc["bufferViews"]) {
      const size_t b = view["buffer"].get<size_t>();
      if (b >= offset.size())
        return Error{file + ": a bufferView names buffers/" + std::to_string(b) + ", which does not exist"};
      view["buffer"] = 0;
      view["byteOffset"] = view.value("byteOffset", size_t(0)) + offset[b];
      // EXT_meshopt_compression keeps the compressed bytes in a second reference to a buffer.
      if (view.contains("extensions") && view["extensions"].contains("EXT_meshopt_compression")) {
        json& mo = view["extensions"]["EXT_meshopt_compression"];
        const size_t mb = mo.value("buffer", size_t(0));
        if (mb < offset.size()) {
          mo["buffer"] = 0;
          mo["byteOffset"] = mo.value("byteOffset", size_t(0)) + offset[mb];
        }
      }
    }
  if (doc.contains("images"))
    for (size_t i = 0; i < doc["images"].size(); ++i) {
      json& image = doc["images"][i];
      if (!image.contains("uri")) continue;  // already in a bufferView
      const std::vector<unsigned char>& bytes =
          i < model.images.size() ? model.images[i].image : std::vector<unsigned char>{};
      if (bytes.empty())
        return Error{file + ": images/" + std::to_string(i) + ": its data could not be read (uri " +
                     image["uri"].get<std::string>().substr(0, 80) + ")"};
      image.erase("uri");
      image["bufferView"] = out.add_view(bytes.data(), bytes.size(), 0);
      if (!image.contains("mimeType")) {
        const std::string mime = image_mime_from_bytes(bytes);
        image["mimeType"] = mime.empty() ? "image/png" : mime;
      }
    }
  return out;
}

}  // namespace tangible::io
