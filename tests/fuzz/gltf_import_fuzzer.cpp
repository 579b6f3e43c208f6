// libFuzzer harness for the glTF importer: any bytes, as a .glb or a self-contained .gltf, must give a Rig
// or an error message, never a crash, a hang or a sanitizer report. See tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/gltf_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  tangible::io::ImportOptions options;
  auto rig = tangible::io::import_gltf_from_memory(bytes, "fuzz.glb", options);
  if (rig.ok()) {
    // Touch what the importer promises so that a broken invariant shows up as a crash here.
    const auto& mesh = rig->mesh;
    for (uint32_t i : mesh.indices)
      if (i >= static_cast<uint32_t>(mesh.vertex_count())) __builtin_trap();
    for (int v = 0; v < mesh.vertex_count(); ++v)
      for (int k = 0; k < tangible::kMaxInfluences; ++k)
        if (mesh.joints(v, k) >= rig->skeleton.joint_count()) __builtin_trap();
    for (int j = 0; j < rig->skeleton.joint_count(); ++j)
      if (rig->skeleton.parents[j] >= j) __builtin_trap();
  } else if (rig.error().empty()) {
    __builtin_trap();
  }
  return 0;
}
