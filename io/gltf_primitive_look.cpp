#include "io/gltf_primitive_look.h"

namespace tangible::io {

Status read_primitive_look(const PrimitiveSource& src, GltfMaterial& material, std::vector<std::string>& warnings,
                           PrimitiveLook& out) {
  const size_t nv = src.vertex_count;
  out = {};
  if (material.look.base_color_image >= 0) {
    const std::string name = "TEXCOORD_" + std::to_string(material.texcoord_set);
    const int ta = src.attribute(name);
    if (ta < 0) {
      warnings.push_back(src.doc.filename + ": " + src.path + ": has no " + name +
                         " for its material's base colour texture; the part shows its base colour factor");
      material.look.base_color_image = -1;
    } else {
      const std::string user = src.attribute_path(name);
      if (Status st = check_accessor_format(
              src.doc, ta, user, {TINYGLTF_TYPE_VEC2},
              {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
               TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
          !st)
        return st;
      if (Status st = src.check_vertex_count(ta, user); !st) return st;
      auto td = read_accessor(src.doc, ta, user);
      if (!td) return Error{td.error()};
      out.texcoords.resize(nv);
      for (size_t v = 0; v < nv; ++v) out.texcoords[v] = Eigen::Vector2f(float(td->at(v, 0)), float(td->at(v, 1)));
    }
  }
  if (const int ca = src.attribute("COLOR_0"); ca >= 0) {
    const std::string user = src.attribute_path("COLOR_0");
    if (Status st = check_accessor_format(src.doc, ca, user, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                                          {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        !st)
      return st;
    if (Status st = src.check_vertex_count(ca, user); !st) return st;
    auto cd = read_accessor(src.doc, ca, user);
    if (!cd) return Error{cd.error()};
    if (cd->integer) {  // glTF requires normalized integers here; raw 0..255 would not be colours
      warnings.push_back(src.doc.filename + ": " + accessor_name(ca, user) +
                         ": integer colours are not normalized; vertex colours are left out");
      return {};
    }
    out.colors.resize(nv);
    for (size_t v = 0; v < nv; ++v)
      out.colors[v] = Eigen::Vector4f(float(cd->at(v, 0)), float(cd->at(v, 1)), float(cd->at(v, 2)),
                                      cd->components == 4 ? float(cd->at(v, 3)) : 1.0f);
  }
  return {};
}

}  // namespace tangible::io
