#include "io/gltf_document.h"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "io/gltf_compression.h"
#include "io/gltf_material.h"
#include "io/gltf_schema.h"

namespace tangible::io {
namespace {

using nlohmann::json;

constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

uint32_t read_u32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

Error fail(const std::string& file, const std::string& what) { return Error{file + ": " + what}; }

// Extensions that may be required without changing anything we read (materials, textures, lights) and
// mesh quantization, whose integer vertex types the accessor reader handles.
bool harmless_required_extension(const std::string& ext) {
  for (const char* prefix : {"KHR_materials_", "KHR_texture_", "EXT_texture_", "KHR_lights_punctual",
                             "KHR_mesh_quantization"})
    if (ext.rfind(prefix, 0) == 0) return true;
  return false;
}

// GLB framing: returns the JSON chunk text and the BIN chunk size (0 if none).
Result<std::string> split_glb(const std::vector<unsigned char>& data, const std::string& file, size_t* bin_size) {
  *bin_size = 0;
  if (data.size() < 12) return fail(file, "file too short for a GLB header (" + std::to_string(data.size()) + " bytes)");
  const uint32_t version = read_u32(&data[4]);
  const uint32_t length = read_u32(&data[8]);
  if (version != 2)
    return fail(file, "GLB container version " + std::to_string(version) + " (glTF " + std::to_string(version) +
                          ".0) is not supported; only glTF 2.0");
  if (length > data.size())
    return fail(file, "GLB header says " + std::to_string(length) + " bytes but the file has " +
                          std::to_string(data.size()) + " (truncated)");
  size_t offset = 12;
  int chunk = 0;
  std::string json_text;
  bool have_json = false;
  while (offset < length) {
    if (offset + 8 > length) return fail(file, "truncated GLB chunk header at byte " + std::to_string(offset));
    const uint32_t chunk_len = read_u32(&data[offset]);
    const uint32_t chunk_type = read_u32(&data[offset + 4]);
    const size_t start = offset + 8;
    if (uint64_t(start) + chunk_len > length)
      return fail(file, "GLB chunk " + std::to_string(chunk) + " runs past the end of the file");
    if (chunk == 0) {
      if (chunk_type != kChunkJson) return fail(file, "the first GLB chunk is not JSON");
      json_text.assign(reinterpret_cast<const char*>(&data[start]), chunk_len);
      have_json = true;
    } else if (chunk_type == kChunkBin) {
      if (chunk != 1) return fail(file, "the BIN chunk must be the second GLB chunk");
      *bin_size = chunk_len;
    }
    offset = start + chunk_len;
    ++chunk;
  }
  if (!have_json) return fail(file, "GLB file has no JSON chunk");
  // The spec pads with spaces; some writers pad with NULs.
  while (!json_text.empty() && json_text.back() == '\0') json_text.pop_back();
  return json_text;
}

Result<std::vector<unsigned char>> read_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Error{what + " (it is a folder)"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{what + " (" + std::strerror(errno) + ")"};
  std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Error{what + " (read error)"};
  return data;
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// Buffers must exist and be long enough before tinygltf reads them, so that the message names the file.
Status check_buffers(const json& doc, const std::string& file, const std::string& base_dir, bool is_glb,
                     size_t bin_size) {
  if (!doc.contains("buffers")) return {};
  const json& buffers = doc["buffers"];
  for (size_t i = 0; i < buffers.size(); ++i) {
    const std::string where = "buffers/" + std::to_string(i);
    const uint64_t length = buffers[i]["byteLength"].get<uint64_t>();
    if (!buffers[i].contains("uri") && is_meshopt_fallback_buffer(buffers[i])) continue;  // gltf_compression.h
    if (!buffers[i].contains("uri")) {
      if (!is_glb || i != 0) return fail(file, where + " has no uri and is not the GLB BIN chunk");
      if (bin_size < length)
        return fail(file, where + ": byteLength is " + std::to_string(length) + " but the GLB BIN chunk has " +
                              std::to_string(bin_size) + " bytes");
      continue;
    }
    const std::string uri = buffers[i]["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      if (uri.find(";base64,") == std::string::npos)
        return fail(file, where + ": only base64 data: URIs are supported");
      continue;  // tinygltf decodes it; the length is checked after loading
    }
    const size_t colon = uri.find(':');
    if (colon != std::string::npos && uri.find('/') > colon && colon > 1)
      return fail(file, where + ": URI scheme of \"" + uri + "\" is not supported (only relative paths and data:)");
    if (base_dir.empty()) return fail(file, where + ": refers to the external file \"" + uri + "\"");
    const std::filesystem::path p = std::filesystem::path(base_dir) / percent_decode(uri);
    std::error_code ec;
    const bool exists = std::filesystem::is_regular_file(p, ec);
    if (!exists) return fail(file, where + ": cannot read \"" + uri + "\" (No such file or directory)");
    const uint64_t size = std::filesystem::file_size(p, ec);
    if (ec) return fail(file, where + ": cannot read \"" + uri + "\" (" + ec.message() + ")");
    if (size < length)
      return fail(file, where + ": byteLength is " + std::to_string(length) + " but \"" + uri + "\" has only " +
                            std::to_string(size) + " bytes");
  }
  const json* views = doc.contains("bufferViews") ? &doc["bufferViews"] : nullptr;
  for (size_t i = 0; views && i < views->size(); ++i) {
    const json& v = (*views)[i];
    const uint64_t end = v.value("byteOffset", uint64_t(0)) + v["byteLength"].get<uint64_t>();
    const size_t b = v["buffer"].get<size_t>();
    const uint64_t length = buffers[b]["byteLength"].get<uint64_t>();
    if (end > length)
      return fail(file, "bufferViews/" + std::to_string(i) + ": ends at byte " + std::to_string(end) +
                            ", past the end of buffers/" + std::to_string(b) + " (" + std::to_string(length) +
                            " bytes)");
  }
  return {};
}

// Parent of every node and a parents-first order; refuses two parents and cycles.
Status node_graph(const json& doc, const std::string& file, std::vector<int>& parent, std::vector<int>& order) {
  const size_t n = doc.contains("nodes") ? doc["nodes"].size() : 0;
  parent.assign(n, -1);
  order.clear();
  for (size_t i = 0; i < n; ++i) {
    const json& node = doc["nodes"][i];
    if (!node.contains("children")) continue;
    for (const json& c : node["children"]) {
      const size_t ci = c.get<size_t>();
      if (ci == i) return fail(file, "nodes/" + std::to_string(i) + " lists itself as a child");
      if (parent[ci] != -1)
        return fail(file, "nodes/" + std::to_string(ci) + " has two parents (nodes/" + std::to_string(parent[ci]) +
                              " and nodes/" + std::to_string(i) + ")");
      parent[ci] = static_cast<int>(i);
    }
  }
  std::vector<int> stack;
  for (int i = static_cast<int>(n) - 1; i >= 0; --i)
    if (parent[i] == -1) stack.push_back(i);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    order.push_back(v);
    const json& node = doc["nodes"][v];
    if (!node.contains("children")) continue;
    for (size_t k = node["children"].size(); k-- > 0;) stack.push_back(node["children"][k].get<int>());
  }
  if (order.size() != n) return fail(file, "the node hierarchy has a cycle");
  for (size_t i = 0; i < n; ++i) {
    const json& node = doc["nodes"][i];
    if (node.contains("matrix") && (node.contains("translation") || node.contains("rotation") || node.contains("scale")))
      return fail(file, "nodes/" + std::to_string(i) + " has both matrix and TRS properties");
  }
  return {};
}

}  // namespace

Result<GltfDocument> load_gltf_document_from_memory(const std::vector<unsigned char>& data,
                                                    const std::string& file, const std::string& base_dir) {
  const bool is_glb = data.size() >= 4 && std::memcmp(data.data(), "glTF", 4) == 0;
  size_t bin_size = 0;
  std::string text;
  if (is_glb) {
    auto split = split_glb(data, file, &bin_size);
    if (!split) return Error{split.error()};
    text = std::move(split.value());
  } else {
    text.assign(data.begin(), data.end());
  }
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF)
    text.erase(0, 3);
  if (text.empty()) return fail(file, is_glb ? "the GLB JSON chunk is empty" : "the file is empty");
  size_t first = text.find_first_not_of(" \t\r\n");
  if (!is_glb && (first == std::string::npos || (text[first] != '{' && text[first] != '[')))
    return fail(file, "not a glTF file: the content is neither GLB nor JSON");
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    std::string what = e.what();
    if (const size_t b = what.find("] "); what.rfind("[json.exception", 0) == 0 && b != std::string::npos) what.erase(0, b + 2);
    return fail(file, "invalid JSON (" + what + ")");
  }
  if (!doc.is_object()) return fail(file, "the top-level JSON value is not an object");
  if (doc.contains("asset") && doc["asset"].is_object() && doc["asset"].contains("version") &&
      doc["asset"]["version"].is_string()) {
    const std::string version = doc["asset"]["version"].get<std::string>();
    if (version.rfind("2.", 0) != 0)
      return fail(file, "glTF version \"" + version + "\" is not supported; only glTF 2.0");
  } else if (!doc.contains("asset") || !doc["asset"].is_object()) {
    return fail(file, "no \"asset\" object: not a glTF 2.0 file");
  }
  if (Status s = check_gltf_schema(doc); !s) return fail(file, s.error());
  if (doc.contains("extensionsRequired"))
    for (const json& ext : doc["extensionsRequired"])
      if (!harmless_required_extension(ext.get<std::string>()) &&
          !is_decoded_compression_extension(ext.get<std::string>()))
        return fail(file, "requires extension " + ext.get<std::string>() + ", which Tangible does not support");
  if (Status s = check_buffers(doc, file, base_dir, is_glb, bin_size); !s) return Error{s.error()};

  GltfDocument out;
  out.filename = file;
  if (Status s = node_graph(doc, file, out.parent, out.order); !s) return Error{s.error()};

  tinygltf::TinyGLTF loader;
  // Images are kept encoded, not decoded (io/gltf_material.h decodes the base colour textures it needs):
  // missing or corrupt textures never fail a rig.
  loader.SetImageLoader(keep_encoded_gltf_image, nullptr);
  std::string err, warn;
  bool ok;
  // Meshopt fallback buffers and Draco indices are what tinygltf cannot read as they are (io/gltf_compression.h).
  const std::vector<unsigned char> patched = tinygltf_readable_input(doc, data, is_glb);
  const std::vector<unsigned char>& glb = patched.empty() ? data : patched;
  const std::string ascii = patched.empty() || is_glb ? text : std::string(patched.begin(), patched.end());
  if (is_glb) {
    ok = loader.LoadBinaryFromMemory(&out.model, &err, &warn, glb.data(), static_cast<unsigned int>(glb.size()),
                                     base_dir);
  } else {
    ok = loader.LoadASCIIFromString(&out.model, &err, &warn, ascii.data(), static_cast<unsigned int>(ascii.size()),
                                    base_dir);
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ' ';
    return fail(file, "tinygltf cannot read it: " + (err.empty() ? std::string("unknown error") : err));
  }
  // tinygltf must agree with the JSON we checked; anything else would mean it misparsed.
  if (out.model.nodes.size() != out.parent.size()) return fail(file, "tinygltf read a different number of nodes");
  auto compression = decode_gltf_compression(file, doc, out.model);  // Draco, meshopt: a plain file after this
  if (!compression) return Error{compression.error()};
  out.compression = compression.value();
  for (size_t i = 0; i < out.model.buffers.size(); ++i) {
    const uint64_t length = doc["buffers"][i]["byteLength"].get<uint64_t>();
    if (out.model.buffers[i].data.size() < length)
      return fail(file, "buffers/" + std::to_string(i) + ": byteLength is " + std::to_string(length) +
                            " but only " + std::to_string(out.model.buffers[i].data.size()) + " bytes are available");
  }
  out.json = std::move(doc);
  return out;
}

Result<GltfDocument> load_gltf_document(const std::string& path) {
  const std::string file = std::filesystem::path(path).filename().string();
  auto data = read_file(path, file + ": cannot read file");
  if (!data) return Error{data.error()};
  std::error_code ec;
  const std::string base_dir = std::filesystem::absolute(path, ec).parent_path().string();
  return load_gltf_document_from_memory(data.value(), file, base_dir);
}

}  // namespace tangible::io
