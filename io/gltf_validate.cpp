#include "io/gltf_validate.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "io/gltf_accessor.h"

namespace tangible::io {

Status validate_gltf_contents(const GltfDocument& doc) {
  const auto& m = doc.model;
  const std::string& file = doc.filename;
  for (size_t mi = 0; mi < m.meshes.size(); ++mi) {
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = m.meshes[mi].primitives[pi];
      const std::string pw = "meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(pi);
      // The vertex count is POSITION's (the mesh stage refuses a primitive without it), else the first
      // attribute's: read first, so that a mismatch names the attribute that differs from it.
      std::vector<std::pair<std::string, int>> attributes(prim.attributes.begin(), prim.attributes.end());
      std::stable_partition(attributes.begin(), attributes.end(),
                            [](const auto& a) { return a.first == "POSITION"; });
      size_t count = 0;
      for (size_t k = 0; k < attributes.size(); ++k) {
        const auto& [name, acc] = attributes[k];
        const std::string user = pw + "/attributes/" + name;
        // NaN skin weights are repaired by the mesh stage (gltf_skin_weights.h); NaN elsewhere is refused.
        const NonFinite nan = name.rfind("WEIGHTS_", 0) == 0 ? NonFinite::kKeepNaN : NonFinite::kRefuse;
        auto data = read_accessor(doc, acc, user, nan);
        if (!data) return Error{data.error()};
        if (k > 0 && data->count != count)
          return Error{file + ": " + accessor_name(acc, user) + ": has " + std::to_string(data->count) +
                       " elements but " + attributes[0].first + " has " + std::to_string(count)};
        count = data->count;
      }
      for (size_t ti = 0; ti < prim.targets.size(); ++ti)
        for (const auto& [name, acc] : prim.targets[ti])
          if (auto data = read_accessor(doc, acc, pw + "/targets/" + std::to_string(ti) + "/" + name); !data)
            return Error{data.error()};
      if (prim.indices >= 0) {
        const std::string user = pw + "/indices";
        if (Status st = check_accessor_format(
                doc, prim.indices, user, {TINYGLTF_TYPE_SCALAR},
                {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
            !st)
          return st;
        auto idx = read_accessor(doc, prim.indices, user);
        if (!idx) return Error{idx.error()};
        for (size_t k = 0; k < idx->count; ++k)
          if (idx->values[k] >= double(count))
            return Error{file + ": " + user + ": index " + std::to_string(uint64_t(idx->values[k])) +
                         " at element " + std::to_string(k) + " is out of range (the primitive has " +
                         std::to_string(count) + " vertices)"};
      }
    }
  }
  for (size_t si = 0; si < m.skins.size(); ++si)
    if (m.skins[si].inverseBindMatrices >= 0)
      if (auto d = read_accessor(doc, m.skins[si].inverseBindMatrices,
                                 "skins/" + std::to_string(si) + "/inverseBindMatrices");
          !d)
        return Error{d.error()};
  for (size_t ai = 0; ai < m.animations.size(); ++ai) {
    for (size_t si = 0; si < m.animations[ai].samplers.size(); ++si) {
      const auto& smp = m.animations[ai].samplers[si];
      const std::string sw = "animations/" + std::to_string(ai) + "/samplers/" + std::to_string(si);
      auto in = read_accessor(doc, smp.input, sw + "/input");
      if (!in) return Error{in.error()};
      for (size_t k = 1; k < in->values.size(); ++k)
        if (!(in->values[k] > in->values[k - 1]))
          return Error{file + ": " + accessor_name(smp.input, sw + "/input") +
                       ": key times are not strictly increasing at key " + std::to_string(k - 1)};
      if (auto out = read_accessor(doc, smp.output, sw + "/output"); !out) return Error{out.error()};
    }
  }
  return {};
}

}  // namespace tangible::io
