// A small valid skinned glTF built in the test (two joints, a quad, one clip), which tests break on purpose.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tangible::test {

inline std::string base64(const std::vector<unsigned char>& data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    uint32_t v = uint32_t(data[i]) << 16;
    if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
    if (i + 2 < data.size()) v |= data[i + 2];
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? table[v & 63] : '=';
  }
  return out;
}

struct TestGltf {
  nlohmann::json doc;
  std::vector<unsigned char> bin;

  // Appends raw values to the buffer and adds a bufferView + accessor; returns the accessor index.
  template <class T>
  int add_accessor(const std::vector<T>& values, int component_type, const char* type, size_t count) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t offset = bin.size();
    bin.resize(offset + values.size() * sizeof(T));
    std::memcpy(bin.data() + offset, values.data(), values.size() * sizeof(T));
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}});
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1}, {"componentType", component_type},
                                {"count", count}, {"type", type}});
    return static_cast<int>(doc["accessors"].size()) - 1;
  }

  // .gltf text with the buffer embedded as a base64 data: URI.
  std::vector<unsigned char> gltf_bytes() const {
    nlohmann::json d = doc;
    d["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()},
                                           {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    const std::string text = d.dump();
    return std::vector<unsigned char>(text.begin(), text.end());
  }

  // .glb with the buffer in the BIN chunk.
  std::vector<unsigned char> glb_bytes(uint32_t version = 2) const {
    nlohmann::json d = doc;
    d["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
    std::string text = d.dump();
    while (text.size() % 4) text += ' ';
    std::vector<unsigned char> b = bin;
    while (b.size() % 4) b.push_back(0);
    // (Initialised rather than inserted into: GCC 12 warns falsely on inserting a list into an empty vector.)
    std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
    auto u32 = [&](uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
    };
    u32(version);
    u32(static_cast<uint32_t>(12 + 8 + text.size() + 8 + b.size()));
    u32(static_cast<uint32_t>(text.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    u32(static_cast<uint32_t>(b.size()));
    u32(0x004E4942);
    out.insert(out.end(), b.begin(), b.end());
    return out;
  }
};

// Node 0: the skinned mesh node. Node 1: root joint "hip" at
// the origin, node 2: joint "knee" 1 above it, node 3: joint "target", a control bone no vertex uses.
// A quad from y = 0 to y = 2, bottom half on hip, top half on knee; weights of vertex 3 sum to 0.5.
// Accessors: 0 POSITION, 1 JOINTS_0, 2 WEIGHTS_0, 3 indices, 4 IBMs, 5 times, 6 knee rotations (LINEAR),
// 7 hip translations (STEP).
inline TestGltf make_test_gltf() {
  TestGltf g;
  g.doc = {{"asset", {{"version", "2.0"}}},
           {"scene", 0},
           {"scenes", {{{"nodes", {0, 1}}}}},
           {"nodes",
            {{{"name", "body"}, {"mesh", 0}, {"skin", 0}},
             {{"name", "hip"}, {"children", {2, 3}}},
             {{"name", "knee"}, {"translation", {0.0, 1.0, 0.0}}},
             {{"name", "target"}, {"translation", {0.0, 0.0, 1.0}}}}},
           {"bufferViews", nlohmann::json::array()},
           {"accessors", nlohmann::json::array()}};
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 1, 2, 0, 0, 2, 0};
  const std::vector<uint8_t> joints = {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  const std::vector<float> weights = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0, 0, 0};
  const std::vector<uint16_t> indices = {0, 1, 2, 0, 2, 3};
  // Inverse bind matrices (column-major): hip at the origin, knee at y = 1, target at z = 1.
  std::vector<float> ibm;
  // (The translations are named arrays: compound literals in the loop's list would be destroyed before the
  // body reads them.)
  const std::array<std::array<float, 3>, 3> translations = {{{0, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
  for (const std::array<float, 3>& t : translations) {
    const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, t[0], t[1], t[2], 1};
    ibm.insert(ibm.end(), m, m + 16);
  }
  const std::vector<float> times = {0.0f, 1.0f};
  const float s = 0.70710678f;
  const std::vector<float> knee_rot = {0, 0, 0, 1, 0, 0, s, s};  // identity -> 90 degrees about z
  const std::vector<float> hip_t = {0, 0, 0, 0, 0.5f, 0};
  g.add_accessor(pos, 5126, "VEC3", 4);
  g.doc["accessors"][0]["min"] = {0, 0, 0};
  g.doc["accessors"][0]["max"] = {1, 2, 0};
  g.add_accessor(joints, 5121, "VEC4", 4);
  g.add_accessor(weights, 5126, "VEC4", 4);
  g.add_accessor(indices, 5123, "SCALAR", 6);
  g.add_accessor(ibm, 5126, "MAT4", 3);
  g.add_accessor(times, 5126, "SCALAR", 2);
  g.add_accessor(knee_rot, 5126, "VEC4", 2);
  g.add_accessor(hip_t, 5126, "VEC3", 2);
  nlohmann::json prim;
  prim["attributes"] = {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}};
  prim["indices"] = 3;
  nlohmann::json mesh;
  mesh["name"] = "quad";
  mesh["primitives"] = nlohmann::json::array({prim});
  g.doc["meshes"] = nlohmann::json::array({mesh});
  nlohmann::json skin;
  skin["joints"] = {1, 2, 3};
  skin["inverseBindMatrices"] = 4;
  g.doc["skins"] = nlohmann::json::array({skin});
  nlohmann::json anim;
  anim["name"] = "bend";
  anim["samplers"] = nlohmann::json::array({nlohmann::json{{"input", 5}, {"output", 6}},
                                            nlohmann::json{{"input", 5}, {"output", 7}, {"interpolation", "STEP"}}});
  nlohmann::json ch0, ch1;
  ch0["sampler"] = 0;
  ch0["target"] = {{"node", 2}, {"path", "rotation"}};
  ch1["sampler"] = 1;
  ch1["target"] = {{"node", 1}, {"path", "translation"}};
  anim["channels"] = nlohmann::json::array({ch0, ch1});
  g.doc["animations"] = nlohmann::json::array({anim});
  return g;
}

}  // namespace tangible::test
