#include "io/gltf_write.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace tangible::io {
namespace {

using nlohmann::json;

void put_le32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

std::string base64_of(const std::vector<uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0);
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

// The JSON with its buffers entry: the one buffer, padded to 4 bytes, or none when there is no data.
json with_buffer(const GltfBuilder& built, const std::vector<uint8_t>& bin, const std::string& uri) {
  json doc = built.doc;
  doc.erase("buffers");
  if (!bin.empty()) {
    json buffer = {{"byteLength", bin.size()}};
    if (!uri.empty()) buffer["uri"] = uri;
    doc["buffers"] = json::array({buffer});
  }
  return doc;
}

Result<std::string> json_text(const json& doc, const std::string& name, int indent) {
  try {
    return doc.dump(indent);
  } catch (const json::exception& e) {
    return Error{name + ": cannot write the glTF JSON (" + std::string(e.what()) + ")"};
  }
}

Status write_bytes_atomically(const std::string& path, const void* data, size_t bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Error{path + ": cannot open for writing"};
    f.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    if (!f) return Error{path + ": write failed"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{path + ": cannot move the written file into place: " + ec.message()};
  return {};
}

std::vector<uint8_t> padded_bin(const GltfBuilder& built) {
  std::vector<uint8_t> bin = built.bin;
  while (bin.size() % 4 != 0) bin.push_back(0);
  return bin;
}

}  // namespace

Result<std::vector<uint8_t>> gltf_glb_bytes(const GltfBuilder& built, const std::string& name) {
  const std::vector<uint8_t> bin = padded_bin(built);
  auto text = json_text(with_buffer(built, bin, ""), name, -1);
  if (!text) return Error{text.error()};
  while (text->size() % 4 != 0) text->push_back(' ');
  std::vector<uint8_t> out;
  const size_t total = 12 + 8 + text->size() + (bin.empty() ? 0 : 8 + bin.size());
  out.reserve(total);
  put_le32(out, 0x46546C67);  // "glTF"
  put_le32(out, 2);
  put_le32(out, static_cast<uint32_t>(total));
  put_le32(out, static_cast<uint32_t>(text->size()));
  put_le32(out, 0x4E4F534A);  // "JSON"
  out.insert(out.end(), text->begin(), text->end());
  if (!bin.empty()) {
    put_le32(out, static_cast<uint32_t>(bin.size()));
    put_le32(out, 0x004E4942);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

Status write_gltf(const GltfBuilder& built, const std::string& path, GltfBufferFile buffer_file) {
  const std::filesystem::path p(path);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string name = p.filename().string();
  if (ext == ".glb" || ext == ".vrm" || ext == ".vrma") {  // VRM and VRM Animation files are binary glTF
    auto bytes = gltf_glb_bytes(built, name);
    if (!bytes) return Error{bytes.error()};
    return write_bytes_atomically(path, bytes->data(), bytes->size());
  }
  if (ext != ".gltf") return Error{name + ": unknown extension (want .glb, .gltf, .vrm or .vrma)"};
  const std::vector<uint8_t> bin = padded_bin(built);
  std::string uri;
  if (!bin.empty() && buffer_file == GltfBufferFile::kEmbedded) {
    uri = "data:application/octet-stream;base64," + base64_of(bin);
  } else if (!bin.empty()) {
    uri = p.stem().string() + ".bin";
    if (Status s = write_bytes_atomically((p.parent_path() / uri).string(), bin.data(), bin.size()); !s)
      return s;
  }
  auto text = json_text(with_buffer(built, bin, uri), name, 2);
  if (!text) return Error{text.error()};
  text->push_back('\n');
  return write_bytes_atomically(path, text->data(), text->size());
}

}  // namespace tangible::io
