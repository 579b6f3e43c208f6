// Test helpers for compressed glTF files: GLB bytes apart and back together, the corpus' compressed files
// made loadable from memory.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tangible::test {

inline std::vector<unsigned char> read_file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A GLB's JSON and BIN chunk (the first two chunks).
struct GlbParts {
  nlohmann::json doc;
  std::vector<unsigned char> bin;
};

inline uint32_t glb_word(const std::vector<unsigned char>& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

inline GlbParts split_glb_parts(const std::vector<unsigned char>& glb) {
  GlbParts parts;
  const uint32_t json_length = glb_word(glb, 12);
  parts.doc = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);
  const size_t bin_at = 20 + json_length;
  if (bin_at + 8 <= glb.size()) {
    const uint32_t bin_length = glb_word(glb, bin_at);
    parts.bin.assign(glb.begin() + bin_at + 8, glb.begin() + bin_at + 8 + bin_length);
  }
  return parts;
}

inline std::vector<unsigned char> join_glb_parts(const GlbParts& parts) {
  std::string text = parts.doc.dump();
  while (text.size() % 4) text += ' ';
  std::vector<unsigned char> bin = parts.bin;
  while (bin.size() % 4) bin.push_back(0);
  // (Initialised rather than inserted into: GCC 12 warns falsely on inserting a list into an empty vector.)
  std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
  auto word = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  word(2);
  word(static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  word(static_cast<uint32_t>(text.size()));
  word(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  word(static_cast<uint32_t>(bin.size()));
  word(0x004E4942);
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

// The corpus' CesiumMan_Draco (.gltf + 0.bin + a texture) as one GLB: buffer 0 in the BIN chunk, the
// material's texture left out (the mesh is what is tested).
inline GlbParts cesium_draco_parts(const std::filesystem::path& folder) {
  GlbParts parts;
  std::ifstream in(folder / "CesiumMan.gltf");
  parts.doc = nlohmann::json::parse(in);
  parts.bin = read_file_bytes(folder / "0.bin");
  parts.doc["buffers"][0].erase("uri");
  for (const char* key : {"materials", "textures", "images", "samplers"}) parts.doc.erase(key);
  for (auto& mesh : parts.doc["meshes"])
    for (auto& prim : mesh["primitives"]) prim.erase("material");
  return parts;
}

}  // namespace tangible::test
