#include "io/gltf_schema.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace tangible::io {
namespace {

using nlohmann::json;

// The schema, in the notation of the reference reader (../shared/tools/gltfref.py): an object maps a
// property to a rule; a rule is a token string, a nested object, or a one-element array [rule] (a non-empty
// array of that rule). A token ending in '!' is required; "_required" lists required non-token properties.
// Tokens: str, bool, num, uint, stride, num[N], num[], str[], id:<array>, ids:<array>, idmap:<array>,
// uintmap, enum(a|b|...). id:@samplers indexes the enclosing animation's samplers.
constexpr const char* kSchema = R"schema({
 "asset": {"version": "str!", "minVersion": "str", "generator": "str", "copyright": "str"},
 "scene": "id:scenes",
 "extensionsUsed": "str[]",
 "extensionsRequired": "str[]",
 "scenes": [{"nodes": "ids:nodes"}],
 "nodes": [{"camera": "id:cameras", "children": "ids:nodes", "skin": "id:skins", "matrix": "num[16]",
            "mesh": "id:meshes", "rotation": "num[4]", "scale": "num[3]", "translation": "num[3]",
            "weights": "num[]"}],
 "meshes": [{"primitives": [{"attributes": "idmap:accessors", "indices": "id:accessors",
                             "material": "id:materials", "mode": "enum(0|1|2|3|4|5|6)",
                             "targets": ["idmap:accessors"], "_required": ["attributes"],
                             "extensions": {"KHR_draco_mesh_compression": {"bufferView": "id:bufferViews!",
                                                                           "attributes": "uintmap!"}}}],
             "weights": "num[]", "_required": ["primitives"]}],
 "accessors": [{"bufferView": "id:bufferViews", "byteOffset": "uint",
                "componentType": "enum(5120|5121|5122|5123|5125|5126)!", "normalized": "bool",
                "count": "uint!", "type": "enum(SCALAR|VEC2|VEC3|VEC4|MAT2|MAT3|MAT4)!",
                "max": "num[]", "min": "num[]",
                "sparse": {"count": "uint!",
                           "indices": {"bufferView": "id:bufferViews!", "byteOffset": "uint",
                                       "componentType": "enum(5121|5123|5125)!"},
                           "values": {"bufferView": "id:bufferViews!", "byteOffset": "uint"},
                           "_required": ["indices", "values"]}}],
 "bufferViews": [{"buffer": "id:buffers!", "byteOffset": "uint", "byteLength": "uint!",
                  "byteStride": "stride", "target": "enum(34962|34963)",
                  "extensions": {"EXT_meshopt_compression": {
                    "buffer": "id:buffers!", "byteOffset": "uint", "byteLength": "uint!", "byteStride": "uint!",
                    "count": "uint!", "mode": "enum(ATTRIBUTES|TRIANGLES|INDICES)!",
                    "filter": "enum(NONE|OCTAHEDRAL|QUATERNION|EXPONENTIAL)"}}}],
 "buffers": [{"uri": "str", "byteLength": "uint!", "extensions": {"EXT_meshopt_compression": {"fallback": "bool"}}}],
 "skins": [{"inverseBindMatrices": "id:accessors", "skeleton": "id:nodes", "joints": "ids:nodes!"}],
 "animations": [{"channels": [{"sampler": "id:@samplers!",
                               "target": {"node": "id:nodes",
                                          "path": "enum(translation|rotation|scale|weights|pointer)!"},
                               "_required": ["target"]}],
                 "samplers": [{"input": "id:accessors!", "interpolation": "enum(LINEAR|STEP|CUBICSPLINE)",
                               "output": "id:accessors!"}],
                 "_required": ["channels", "samplers"]}],
 "materials": [{"pbrMetallicRoughness": {
                  "baseColorFactor": "num[4]", "baseColorTexture": {"index": "id:textures!", "texCoord": "uint"},
                  "metallicFactor": "num", "roughnessFactor": "num",
                  "metallicRoughnessTexture": {"index": "id:textures!", "texCoord": "uint"}},
                "normalTexture": {"index": "id:textures!", "texCoord": "uint", "scale": "num"},
                "occlusionTexture": {"index": "id:textures!", "texCoord": "uint", "strength": "num"},
                "emissiveTexture": {"index": "id:textures!", "texCoord": "uint"}, "emissiveFactor": "num[3]",
                "alphaMode": "enum(OPAQUE|MASK|BLEND)", "alphaCutoff": "num", "doubleSided": "bool"}],
 "textures": [{"sampler": "id:samplers", "source": "id:images"}],
 "images": [{"uri": "str", "mimeType": "str", "bufferView": "id:bufferViews"}],
 "samplers": [{"magFilter": "enum(9728|9729)", "minFilter": "enum(9728|9729|9984|9985|9986|9987)",
               "wrapS": "enum(33071|33648|10497)", "wrapT": "enum(33071|33648|10497)"}],
 "cameras": [{"type": "enum(perspective|orthographic)!",
              "perspective": {"aspectRatio": "num", "yfov": "num!", "zfar": "num", "znear": "num!"},
              "orthographic": {"xmag": "num!", "ymag": "num!", "zfar": "num!", "znear": "num!"}}],
 "_required": ["asset"]
})schema";

struct SchemaError {
  std::string message;
};

std::string describe(const json& v) {
  if (v.is_boolean()) return std::string("boolean ") + (v.get<bool>() ? "true" : "false");
  if (v.is_number()) return "number " + v.dump();
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.size() > 40) s.resize(40);
    return "string " + json(s).dump();
  }
  if (v.is_array()) return "array";
  if (v.is_object()) return "object";
  return "null";
}

bool is_number(const json& v) { return v.is_number() && std::isfinite(v.get<double>()); }
// glTF says uint32 or larger; tinygltf 2.7 reads several of these into int, so larger values are refused.
constexpr unsigned long long kMaxUint = 0x7fffffffULL;
bool is_uint(const json& v) {
  if (v.is_number_unsigned()) return v.get<unsigned long long>() <= kMaxUint;
  if (v.is_number_integer()) return v.get<long long>() >= 0 && v.get<unsigned long long>() <= kMaxUint;
  return false;
}

class Checker {
 public:
  explicit Checker(const json& root) : root_(root) {}

  void check_object(const json& schema, const json& obj, const std::string& where,
                    const std::map<std::string, size_t>& outer) {
    const std::map<std::string, size_t>* local_ptr = &outer;
    std::map<std::string, size_t> inner;
    if (!obj.is_object()) fail(where, "expected an object, got " + describe(obj));
    for (const auto& [prop, rule] : schema.items()) {
      const bool required =
          (prop == "_required") ? false : rule.is_string() && rule.get<std::string>().back() == '!';
      if (required && !obj.contains(prop)) fail(where, "required property \"" + prop + "\" is missing");
    }
    if (schema.contains("_required"))
      for (const auto& prop : schema["_required"])
        if (!obj.contains(prop.get<std::string>()))
          fail(where, "required property \"" + prop.get<std::string>() + "\" is missing");
    if (obj.contains("name") && !obj["name"].is_string())
      fail(join(where, "name"), "expected a string, got " + describe(obj["name"]));
    if (obj.contains("extensions")) {
      const json& ext = obj["extensions"];
      if (!ext.is_object()) fail(join(where, "extensions"), "expected an object, got " + describe(ext));
      for (const auto& [k, v] : ext.items())
        if (!v.is_object())
          fail(join(join(where, "extensions"), k), "expected an object, got " + describe(v));
    }
    if (obj.contains("samplers") && obj.contains("channels") && obj["samplers"].is_array()) {
      inner = outer;
      inner["@samplers"] = obj["samplers"].size();  // channel.sampler is local to its animation
      local_ptr = &inner;
    }
    for (const auto& [prop, rule] : schema.items()) {
      if (prop == "_required") continue;
      const auto it = obj.find(prop);
      if (it == obj.end()) continue;
      // Empty top-level arrays ("materials": []) are invalid but harmless.
      if (where.empty() && it->is_array() && it->empty()) continue;
      check_rule(rule, *it, join(where, prop), *local_ptr);
    }
  }

 private:
  [[noreturn]] static void fail(const std::string& where, const std::string& what) {
    throw SchemaError{(where.empty() ? std::string("document") : where) + ": " + what};
  }
  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "/" + b; }

  void check_rule(const json& rule, const json& value, const std::string& where,
                  const std::map<std::string, size_t>& local) {
    if (rule.is_object()) {
      check_object(rule, value, where, local);
    } else if (rule.is_array()) {
      if (!value.is_array() || value.empty())
        fail(where, "expected a non-empty array, got " + describe(value));
      for (size_t i = 0; i < value.size(); ++i)
        check_rule(rule[0], value[i], join(where, std::to_string(i)), local);
    } else {
      std::string token = rule.get<std::string>();
      if (!token.empty() && token.back() == '!') token.pop_back();
      check_token(token, value, where, local);
    }
  }

  void check_id(const std::string& array, const json& v, const std::string& at,
                const std::map<std::string, size_t>& local) {
    size_t size = 0;
    std::string shown = array;
    if (array[0] == '@') {
      shown = array.substr(1);
      auto it = local.find(array);
      size = it == local.end() ? 0 : it->second;
    } else if (root_.contains(array) && root_[array].is_array()) {
      size = root_[array].size();
    }
    if (!is_uint(v)) fail(at, "expected an index into " + shown + ", got " + describe(v));
    const unsigned long long i = v.get<unsigned long long>();
    if (i >= size)
      fail(at,
           "index " + std::to_string(i) + " out of range (" + shown + " has " + std::to_string(size) + ")");
  }

  void check_token(const std::string& token, const json& value, const std::string& where,
                   const std::map<std::string, size_t>& local) {
    auto expect = [&](const std::string& what) {
      fail(where, "expected " + what + ", got " + describe(value));
    };
    if (token == "any") return;
    if (token == "str") {
      if (!value.is_string()) expect("a string");
    } else if (token == "bool") {
      if (!value.is_boolean()) expect("a boolean");
    } else if (token == "num") {
      if (!is_number(value)) expect("a finite number");
    } else if (token == "uint") {
      if (!is_uint(value)) expect("a non-negative integer below 2^31");
    } else if (token == "stride") {
      if (!is_uint(value) || value.get<unsigned long long>() < 4 || value.get<unsigned long long>() > 252 ||
          value.get<unsigned long long>() % 4 != 0)
        expect("a byteStride in 4..252, multiple of 4");
    } else if (token.rfind("num[", 0) == 0) {
      const std::string size = token.substr(4, token.size() - 5);
      bool ok = value.is_array() && !value.empty();
      if (ok)
        for (const auto& x : value) ok = ok && is_number(x);
      if (!ok) expect("a non-empty array of finite numbers");
      if (!size.empty() && value.size() != std::stoul(size)) expect("an array of " + size + " numbers");
    } else if (token == "str[]") {
      bool ok = value.is_array();
      if (ok)
        for (const auto& x : value) ok = ok && x.is_string();
      if (!ok) expect("an array of strings");
    } else if (token.rfind("enum(", 0) == 0) {
      const std::string list = "|" + token.substr(5, token.size() - 6) + "|";
      std::string text;
      if (value.is_string())
        text = value.get<std::string>();
      else if (value.is_number_integer() || value.is_number_unsigned())
        text = value.dump();
      std::string shown = token.substr(5, token.size() - 6);
      for (char& c : shown)
        if (c == '|') c = ',';
      if (text.empty() || list.find("|" + text + "|") == std::string::npos) expect("one of " + shown);
    } else if (token.rfind("id:", 0) == 0) {
      check_id(token.substr(3), value, where, local);
    } else if (token.rfind("ids:", 0) == 0) {
      if (!value.is_array()) expect("an array of indices");
      std::set<unsigned long long> seen;
      for (size_t i = 0; i < value.size(); ++i) {
        check_id(token.substr(4), value[i], join(where, std::to_string(i)), local);
        if (!seen.insert(value[i].get<unsigned long long>()).second) fail(where, "indices are not unique");
      }
    } else if (token == "uintmap") {
      if (!value.is_object() || value.empty()) expect("a non-empty object of non-negative integers");
      for (const auto& [k, v] : value.items())
        if (!is_uint(v))
          fail(join(where, k), "expected a non-negative integer below 2^31, got " + describe(v));
    } else if (token.rfind("idmap:", 0) == 0) {
      if (!value.is_object() || value.empty()) expect("a non-empty object of indices");
      for (const auto& [k, v] : value.items()) check_id(token.substr(6), v, join(where, k), local);
    }
  }

  const json& root_;
};

}  // namespace

Status check_gltf_schema(const json& doc) {
  static const json schema = json::parse(kSchema);
  if (!doc.is_object()) return Error{"the top-level JSON value is not an object"};
  try {
    Checker(doc).check_object(schema, doc, "", {});
  } catch (const SchemaError& e) {
    return Error{e.message};
  }
  return {};
}

}  // namespace tangible::io
