#include "io/gltf_compression.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>

#include "io/draco_decode.h"
#include "io/meshopt_decode.h"

namespace tangible::io {
namespace {

using nlohmann::json;

constexpr const char* kDraco = "KHR_draco_mesh_compression";
constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr uint32_t kGlbJsonChunk = 0x4E4F534A;

uint32_t glb_u32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
void put_glb_u32(std::vector<unsigned char>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

const json* extension_of(const json& object, const char* name) {
  if (!object.is_object() || !object.contains("extensions")) return nullptr;
  const json& ext = object["extensions"];
  return ext.is_object() && ext.contains(name) ? &ext[name] : nullptr;
}

void erase_extension(json& object, const char* name) {
  if (!object.contains("extensions")) return;
  object["extensions"].erase(name);
  if (object["extensions"].empty()) object.erase("extensions");
}

void erase_extension_name(json& doc, std::vector<std::string>& used, std::vector<std::string>& required,
                          const char* name) {
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
    if (!doc.contains(list)) continue;
    json kept = json::array();
    for (const json& e : doc[list])
      if (e != name) kept.push_back(e);
    if (kept.empty())
      doc.erase(list);
    else
      doc[list] = kept;
  }
  used.erase(std::remove(used.begin(), used.end(), name), used.end());
  required.erase(std::remove(required.begin(), required.end(), name), required.end());
}

// "meshes/<m>/primitives/<p>/attributes/<A>" (or ".../indices", "skins/<s>", "animations/<a>") of the first
// element reading bufferView `view`; "bufferViews/<view>" alone when nothing reads it.
std::string first_user_of_view(const json& doc, size_t view) {
  const std::string self = "bufferViews/" + std::to_string(view);
  std::vector<size_t> accessors;
  if (doc.contains("accessors"))
    for (size_t a = 0; a < doc["accessors"].size(); ++a)
      if (doc["accessors"][a].value("bufferView", json(-1)) == json(view)) accessors.push_back(a);
  auto uses = [&](const json& index) {
    return index.is_number_unsigned() &&
           std::find(accessors.begin(), accessors.end(), index.get<size_t>()) != accessors.end();
  };
  if (doc.contains("meshes"))
    for (size_t m = 0; m < doc["meshes"].size(); ++m) {
      const json& prims = doc["meshes"][m]["primitives"];
      for (size_t p = 0; p < prims.size(); ++p) {
        const std::string pw = "meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
        for (const auto& [name, a] : prims[p]["attributes"].items())
          if (uses(a)) return pw + "/attributes/" + name + ": " + self;
        if (prims[p].contains("indices") && uses(prims[p]["indices"])) return pw + "/indices: " + self;
      }
    }
  if (doc.contains("skins"))
    for (size_t s = 0; s < doc["skins"].size(); ++s)
      if (doc["skins"][s].contains("inverseBindMatrices") && uses(doc["skins"][s]["inverseBindMatrices"]))
        return "skins/" + std::to_string(s) + "/inverseBindMatrices: " + self;
  if (doc.contains("animations"))
    for (size_t a = 0; a < doc["animations"].size(); ++a)
      for (const json& sampler : doc["animations"][a]["samplers"])
        if (uses(sampler["input"]) || uses(sampler["output"]))
          return "animations/" + std::to_string(a) + ": " + self;
  return self;
}

MeshoptMode meshopt_mode(const std::string& s) {
  return s == "TRIANGLES" ? MeshoptMode::kTriangles
         : s == "INDICES" ? MeshoptMode::kIndices
                          : MeshoptMode::kAttributes;
}
MeshoptFilter meshopt_filter(const std::string& s) {
  if (s == "OCTAHEDRAL") return MeshoptFilter::kOctahedral;
  if (s == "QUATERNION") return MeshoptFilter::kQuaternion;
  if (s == "EXPONENTIAL") return MeshoptFilter::kExponential;
  return MeshoptFilter::kNone;
}

Status decode_meshopt_views(const std::string& file, json& doc, tinygltf::Model& model,
                            GltfCompressionSummary& sum) {
  if (!doc.contains("bufferViews")) return {};
  std::vector<bool> allocated(model.buffers.size(), false);
  for (size_t v = 0; v < doc["bufferViews"].size(); ++v) {
    const json* ext = extension_of(doc["bufferViews"][v], kMeshopt);
    if (!ext) continue;
    auto fail = [&](const std::string& what) {
      return Error{file + ": " + first_user_of_view(doc, v) + " (" + kMeshopt + "): " + what};
    };
    const size_t src_buffer = (*ext)["buffer"].get<size_t>();
    const uint64_t src_offset = ext->value("byteOffset", uint64_t(0));
    const uint64_t src_length = (*ext)["byteLength"].get<uint64_t>();
    MeshoptViewLayout layout;
    layout.mode = meshopt_mode((*ext)["mode"].get<std::string>());
    layout.filter = meshopt_filter(ext->value("filter", std::string("NONE")));
    layout.count = (*ext)["count"].get<size_t>();
    layout.stride = (*ext)["byteStride"].get<size_t>();
    if (Status st = check_meshopt_layout(layout); !st) return fail(st.error());
    if (src_buffer >= model.buffers.size())
      return fail("buffer " + std::to_string(src_buffer) + " does not exist");
    const std::vector<unsigned char>& src = model.buffers[src_buffer].data;
    if (is_meshopt_fallback_buffer(doc["buffers"][src_buffer]))
      return fail("the compressed data is in buffers/" + std::to_string(src_buffer) + ", a fallback buffer");
    if (src_offset + src_length > src.size())
      return fail("the compressed range ends at byte " + std::to_string(src_offset + src_length) +
                  ", past the end of buffers/" + std::to_string(src_buffer) + " (" +
                  std::to_string(src.size()) + " bytes)");
    const uint64_t decoded_size = uint64_t(layout.count) * layout.stride;
    tinygltf::BufferView& view = model.bufferViews[v];
    if (decoded_size > view.byteLength)
      return fail("count x byteStride = " + std::to_string(decoded_size) +
                  " bytes exceed the bufferView's byteLength " + std::to_string(view.byteLength));
    if (layout.mode == MeshoptMode::kAttributes && view.byteStride != 0 && view.byteStride != layout.stride)
      return fail("byteStride " + std::to_string(layout.stride) + " differs from the bufferView's " +
                  std::to_string(view.byteStride));
    auto decoded = decode_meshopt_view(src.data() + src_offset, src_length, layout);
    if (!decoded) return fail(decoded.error());
    // The target: the view's own range of its buffer; a fallback buffer has no data until now.
    const size_t b = static_cast<size_t>(view.buffer);
    const uint64_t length = doc["buffers"][b]["byteLength"].get<uint64_t>();
    if (is_meshopt_fallback_buffer(doc["buffers"][b]) && !allocated[b]) {
      model.buffers[b].data.assign(length, 0);
      allocated[b] = true;
    }
    if (view.byteOffset + decoded_size > model.buffers[b].data.size())
      return fail("the bufferView ends past the end of buffers/" + std::to_string(b));
    std::memcpy(model.buffers[b].data.data() + view.byteOffset, decoded->data(), decoded->size());
    view.extensions.erase(kMeshopt);
    erase_extension(doc["bufferViews"][v], kMeshopt);
    ++sum.meshopt_views;
    sum.compressed_bytes += src_length;
    sum.decoded_bytes += decoded_size;
  }
  // Fallback buffers no view decoded into still get their length (zeros), and lose the flag.
  for (size_t b = 0; b < model.buffers.size(); ++b) {
    if (!is_meshopt_fallback_buffer(doc["buffers"][b])) continue;
    if (!allocated[b]) model.buffers[b].data.assign(doc["buffers"][b]["byteLength"].get<uint64_t>(), 0);
    model.buffers[b].extensions.erase(kMeshopt);
    erase_extension(doc["buffers"][b], kMeshopt);
  }
  erase_extension_name(doc, model.extensionsUsed, model.extensionsRequired, kMeshopt);
  return {};
}

int type_components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  return 0;
}

size_t component_bytes(int component_type) {
  switch (component_type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    default:
      return 4;
  }
}

// One stored component (little-endian, as decoded) as a number: floats as their float value, integers
// as stored (glTF min/max of normalized integers are the integer values).
double component_value(const unsigned char* p, int component_type) {
  switch (component_type) {
    case 5120: return static_cast<int8_t>(p[0]);
    case 5121: return p[0];
    case 5122: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case 5123: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case 5125: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: { float v; std::memcpy(&v, p, 4); return v; }
  }
}

// The decoded data of all Draco primitives: one new buffer, a bufferView per decoded accessor.
struct DracoOutput {
  size_t buffer = 0;            // index of the new buffer in model.buffers and doc["buffers"]
  std::vector<bool> rewritten;  // #accessors: already pointed at decoded data (a second user gets a copy)
};

// Appends `bytes` as a new bufferView and points accessor `a` (or a copy of it, when another Draco
// primitive already rewrote it) at it; returns the accessor index to use.
int store_decoded_accessor(json& doc, tinygltf::Model& model, DracoOutput& out, int a,
                           const std::vector<unsigned char>& bytes, size_t count, bool indices) {
  std::vector<unsigned char>& bin = model.buffers[out.buffer].data;
  while (bin.size() % 4) bin.push_back(0);
  const size_t offset = bin.size();
  bin.insert(bin.end(), bytes.begin(), bytes.end());
  tinygltf::BufferView view;
  view.buffer = static_cast<int>(out.buffer);
  view.byteOffset = offset;
  view.byteLength = bytes.size();
  view.target = indices ? TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER : TINYGLTF_TARGET_ARRAY_BUFFER;
  model.bufferViews.push_back(view);
  doc["bufferViews"].push_back({{"buffer", out.buffer},
                                {"byteOffset", offset},
                                {"byteLength", bytes.size()},
                                {"target", view.target}});
  const int view_index = static_cast<int>(model.bufferViews.size()) - 1;
  int target = a;
  if (out.rewritten[a]) {
    model.accessors.push_back(model.accessors[a]);
    doc["accessors"].push_back(doc["accessors"][a]);
    out.rewritten.push_back(true);
    target = static_cast<int>(model.accessors.size()) - 1;
  }
  out.rewritten[target] = true;
  tinygltf::Accessor& acc = model.accessors[target];
  acc.bufferView = view_index;
  acc.byteOffset = 0;
  acc.count = count;
  acc.sparse = tinygltf::Accessor().sparse;
  json& ja = doc["accessors"][target];
  ja["bufferView"] = view_index;
  ja["byteOffset"] = 0;
  ja["count"] = count;
  ja.erase("sparse");
  // min/max (required on POSITION) as the decoded data has them: quantization moves the extremes, and a
  // pass-through export must match its data (the validator's ACCESSOR_MIN/MAX_MISMATCH).
  if (ja.contains("min") || ja.contains("max")) {
    const int components = type_components(ja["type"].get<std::string>());
    if (components > 0 && count > 0) {
      const size_t size = component_bytes(acc.componentType);
      std::vector<double> lo(components, std::numeric_limits<double>::infinity());
      std::vector<double> hi(components, -std::numeric_limits<double>::infinity());
      for (size_t k = 0; k < count * components; ++k) {
        const double v = component_value(bytes.data() + k * size, acc.componentType);
        lo[k % components] = std::min(lo[k % components], v);
        hi[k % components] = std::max(hi[k % components], v);
      }
      ja["min"] = lo;
      ja["max"] = hi;
      acc.minValues = lo;
      acc.maxValues = hi;
    }
  }
  doc["buffers"][out.buffer]["byteLength"] = bin.size();
  return target;
}

Status decode_draco_primitive(const std::string& file, json& doc, tinygltf::Model& model, DracoOutput& out,
                              size_t m, size_t p, GltfCompressionSummary& sum) {
  json& jprim = doc["meshes"][m]["primitives"][p];
  tinygltf::Primitive& prim = model.meshes[m].primitives[p];
  // tinygltf read the primitive without its indices (tinygltf_readable_input): the JSON has them.
  prim.indices = jprim.contains("indices") ? jprim["indices"].get<int>() : -1;
  const json& ext = jprim["extensions"][kDraco];
  const std::string where = "meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p);
  auto fail = [&](const std::string& what) {
    return Error{file + ": " + where + " (" + kDraco + "): " + what};
  };
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP)
    return fail("mode " + std::to_string(mode) + " cannot be Draco-compressed (only triangles)");
  const size_t v = ext["bufferView"].get<size_t>();
  // Copied: store_decoded_accessor appends to model.bufferViews, which moves its elements.
  const tinygltf::BufferView view = model.bufferViews[v];
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;  // an original buffer, never grown
  if (view.byteOffset + view.byteLength > data.size())
    return fail("bufferViews/" + std::to_string(v) + " ends past the end of its buffer");

  std::vector<std::string> names;
  std::vector<DracoAttributeRequest> requests;
  for (const auto& [name, uid] : ext["attributes"].items()) {
    auto it = prim.attributes.find(name);
    if (it == prim.attributes.end())
      return fail("attribute " + name + " is not among the primitive's attributes");
    const tinygltf::Accessor& acc = model.accessors[it->second];
    const json& jacc = doc["accessors"][it->second];
    DracoAttributeRequest r;
    r.unique_id = uid.get<int>();
    r.components = type_components(jacc["type"].get<std::string>());
    if (r.components == 0 || acc.componentType == TINYGLTF_COMPONENT_TYPE_INT)
      return fail("attributes/" + name + ": accessors/" + std::to_string(it->second) +
                  " has a type Draco cannot hold");
    r.component = static_cast<DracoComponent>(acc.componentType);
    names.push_back(name);
    requests.push_back(r);
  }
  auto decoded = decode_draco_mesh(data.data() + view.byteOffset, view.byteLength, requests);
  if (!decoded) return fail(decoded.error());
  const size_t points = decoded->point_count;
  uint64_t decoded_bytes = 0;
  // The accessors must match the decoded data, but some writers (COLLADA2GLTF: the corpus' CesiumMan) kept
  // the counts from before compression. The extension's conformance rules say to fill the accessors from
  // the decoded data, as three.js, CesiumJS and glTF-Transform do: so do we, and say so.
  size_t stated_points = points;
  for (size_t k = 0; k < names.size(); ++k)
    if (model.accessors[prim.attributes[names[k]]].count != points)
      stated_points = model.accessors[prim.attributes[names[k]]].count;
  if (stated_points != points)
    sum.notes.push_back(where + " (" + kDraco + "): its accessors say " + std::to_string(stated_points) +
                        " vertices, the Draco stream has " + std::to_string(points) +
                        "; the decoded data is used");
  for (size_t k = 0; k < names.size(); ++k) {
    const int a = prim.attributes[names[k]];
    const int stored = store_decoded_accessor(doc, model, out, a, decoded->attributes[k], points, false);
    prim.attributes[names[k]] = stored;
    jprim["attributes"][names[k]] = stored;
    decoded_bytes += decoded->attributes[k].size();
  }
  // Indices in the indices accessor's component type (a new uint32 accessor when the primitive has none).
  const std::vector<uint32_t>& idx = decoded->indices;
  int ctype = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  if (prim.indices >= 0) {
    const tinygltf::Accessor& acc = model.accessors[prim.indices];
    ctype = acc.componentType;
    if (acc.count != idx.size())  // as for the attributes above
      sum.notes.push_back(where + " (" + kDraco + "): its indices accessor says " + std::to_string(acc.count) +
                          " indices, the Draco stream has " + std::to_string(idx.size()) +
                          "; the decoded data is used");
    if (ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ctype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      return fail("indices: accessors/" + std::to_string(prim.indices) +
                  " is not an unsigned integer accessor");
  } else {
    tinygltf::Accessor acc;
    acc.componentType = ctype;
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = idx.size();
    model.accessors.push_back(acc);
    doc["accessors"].push_back({{"componentType", ctype}, {"type", "SCALAR"}, {"count", idx.size()}});
    out.rewritten.push_back(false);
    prim.indices = static_cast<int>(model.accessors.size()) - 1;
  }
  const size_t size = component_bytes(ctype);
  const uint64_t limit = size == 4 ? (uint64_t(1) << 32) : (uint64_t(1) << (8 * size));
  std::vector<unsigned char> bytes(idx.size() * size);
  for (size_t k = 0; k < idx.size(); ++k) {
    if (idx[k] >= limit)
      return fail("indices: index " + std::to_string(idx[k]) +
                  " does not fit the indices accessor's component type");
    const uint32_t i = idx[k];
    std::memcpy(bytes.data() + k * size, &i, size);  // little-endian: the low bytes
  }
  const int stored = store_decoded_accessor(doc, model, out, prim.indices, bytes, idx.size(), true);
  prim.indices = stored;
  jprim["indices"] = stored;
  decoded_bytes += bytes.size();

  prim.extensions.erase(kDraco);
  erase_extension(jprim, kDraco);
  ++sum.draco_primitives;
  sum.compressed_bytes += view.byteLength;
  sum.decoded_bytes += decoded_bytes;
  return {};
}

Status decode_draco_primitives(const std::string& file, json& doc, tinygltf::Model& model,
                               GltfCompressionSummary& sum) {
  bool any = false;
  if (doc.contains("meshes"))
    for (const json& mesh : doc["meshes"])
      for (const json& prim : mesh["primitives"]) any = any || extension_of(prim, kDraco) != nullptr;
  if (!any) {
    erase_extension_name(doc, model.extensionsUsed, model.extensionsRequired, kDraco);
    return {};
  }
  DracoOutput out;
  out.buffer = model.buffers.size();
  model.buffers.emplace_back();
  doc["buffers"].push_back({{"byteLength", 0}});
  if (!doc.contains("bufferViews")) doc["bufferViews"] = json::array();
  if (!doc.contains("accessors")) doc["accessors"] = json::array();
  out.rewritten.assign(model.accessors.size(), false);
  for (size_t m = 0; m < doc["meshes"].size(); ++m)
    for (size_t p = 0; p < doc["meshes"][m]["primitives"].size(); ++p)
      if (extension_of(doc["meshes"][m]["primitives"][p], kDraco))
        if (Status st = decode_draco_primitive(file, doc, model, out, m, p, sum); !st) return st;
  while (model.buffers[out.buffer].data.size() % 4) model.buffers[out.buffer].data.push_back(0);
  doc["buffers"][out.buffer]["byteLength"] = model.buffers[out.buffer].data.size();
  erase_extension_name(doc, model.extensionsUsed, model.extensionsRequired, kDraco);
  return {};
}

}  // namespace

bool is_decoded_compression_extension(const std::string& extension) {
  return extension == kDraco || extension == kMeshopt;
}

bool is_meshopt_fallback_buffer(const json& buffer) {
  const json* ext = extension_of(buffer, kMeshopt);
  return ext && ext->value("fallback", false) == true;
}

std::vector<unsigned char> tinygltf_readable_input(const json& doc, const std::vector<unsigned char>& data,
                                                   bool is_glb) {
  json patched = doc;
  bool changed = false;
  if (patched.contains("buffers"))
    for (json& buffer : patched["buffers"])
      if (is_meshopt_fallback_buffer(buffer) && !buffer.contains("uri")) {
        buffer["uri"] = "data:application/octet-stream;base64,AAAAAA==";
        buffer["byteLength"] = 4;
        changed = true;
      }
  // tinygltf requires a bufferView on every indices accessor; a Draco primitive's indices have none.
  if (patched.contains("meshes"))
    for (json& mesh : patched["meshes"])
      for (json& prim : mesh["primitives"])
        if (extension_of(prim, kDraco) && prim.contains("indices")) {
          prim.erase("indices");
          changed = true;
        }
  if (!changed) return {};
  std::string text = patched.dump();
  if (!is_glb) return std::vector<unsigned char>(text.begin(), text.end());
  // A GLB: the same chunks after the JSON one (the container stage has checked the framing).
  while (text.size() % 4) text += ' ';
  const uint32_t length = glb_u32(&data[8]);
  size_t offset = 12;
  std::vector<unsigned char> rest;
  while (offset + 8 <= length) {
    const uint32_t chunk_length = glb_u32(&data[offset]);
    if (glb_u32(&data[offset + 4]) != kGlbJsonChunk)
      rest.insert(rest.end(), data.begin() + offset, data.begin() + offset + 8 + chunk_length);
    offset += 8 + chunk_length;
  }
  std::vector<unsigned char> out(data.begin(), data.begin() + 8);
  put_glb_u32(out, static_cast<uint32_t>(12 + 8 + text.size() + rest.size()));
  put_glb_u32(out, static_cast<uint32_t>(text.size()));
  put_glb_u32(out, kGlbJsonChunk);
  out.insert(out.end(), text.begin(), text.end());
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

Result<GltfCompressionSummary> decode_gltf_compression(const std::string& file, json& doc,
                                                       tinygltf::Model& model) {
  GltfCompressionSummary sum;
  if (Status st = decode_meshopt_views(file, doc, model, sum); !st) return Error{st.error()};
  if (Status st = decode_draco_primitives(file, doc, model, sum); !st) return Error{st.error()};
  return sum;
}

}  // namespace tangible::io
