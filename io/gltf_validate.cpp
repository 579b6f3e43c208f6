#include "io/gltf_validate.h"

#include "io/gltf_accessor.h"

namespace tangible::io {

Status validate_gltf_contents(const GltfDocument& doc) {
  const auto& m = doc.model;
  const std::string& file = doc.filename;
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = m.meshes[mi].primitives[pi];
      const std::string pw = "meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(pi);
      size_t count = 0;
      bool first = true;
      for (const auto& [name, acc] : prim.attributes) {
        auto data = read_accessor(doc, acc, pw + "/attributes/" + name);
        if (!data) return Error{data.error()};
        if (!first && data->count != count)
          return Error{file + ": " + pw + ": attributes have different counts (" + std::to_string(count) + " and " +
                       std::to_string(data->count) + " in " + name + ")"};
        count = data->count;
        first = false;
      }
      for (size_t ti = 0; ti < prim.targets.size(); ++ti)
        for (const auto& [name, acc] : prim.targets[ti])
          if (auto data = read_accessor(doc, acc, pw + "/targets/" + std::to_string(ti) + "/" + name); !data)
            return Error{data.error()};
      if (prim.indices >= 0) {
        const std::string user = pw + "/indices";
        if (Status st = check_accessor_format(doc, prim.indices, user, {TINYGLTF_TYPE_SCALAR},
                                              {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
            !st)
          return st;
        auto idx = read_accessor(doc, prim.indices, user);
        if (!idx) return Error{idx.error()};
        for (size_t k = 0; k < idx->count; ++k)
          if (idx->values[k] >= double(count))
            return Error{file + ": " + user + ": index " + std::to_string(uint64_t(idx->values[k])) + " at element " +
                         std::to_string(k) + " is out of range (the primitive has " + std::to_string(count) +
                         " vertices)"};
      }
    }
  }
  for (size_t si = 0; si < m.skins.size(); ++si)
    if (m.skins[si].inverseBindMatrices >= 0)
      if (auto d = read_accessor(doc, m.skins[si].inverseBindMatrices, "skins/" + std::to_string(si) + "/inverseBindMatrices"); !d)
        return Error{d.error()};
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    for (size_t si = 0; si < m.animations[ai].samplers.size(); ++si) {
      const auto& smp = m.animations[ai].samplers[si];
      const std::string sw = "animations/" + std::to_string(ai) + "/samplers/" + std::to_string(si);
      auto in = read_accessor(doc, smp.input, sw + "/input");
      if (!in) return Error{in.error()};
      for (size_t k = 1; k < in->values.size(); ++k)
        if (!(in->values[k] > in->values[k - 1]))
          return Error{file + ": " + accessor_name(smp.input, sw + "/input") + ": key times are not strictly increasing at key " +
                       std::to_string(k - 1)};
      if (auto out = read_accessor(doc, smp.output, sw + "/output"); !out) return Error{out.error()};
    }
  }
  return {};
}

}  // namespace tangible::io
