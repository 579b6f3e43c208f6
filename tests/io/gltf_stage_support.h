// The test glTF of gltf_test_file.h loaded by the container stage only, for the direct tests of the
// importer's stages (accessor, skeleton, mesh, skin weights, clips).
#pragma once

#include <cstring>

#include "gltf_test_file.h"
#include "io/gltf_document.h"

namespace tangible::test {

// Loads g as a self-contained .gltf named "stage.gltf"; fails the test if the container stage refuses it.
inline io::GltfDocument load_stage_document(const TestGltf& g) {
  auto doc = io::load_gltf_document_from_memory(g.gltf_bytes(), "stage.gltf", "");
  INFO((doc.ok() ? std::string() : doc.error()));
  REQUIRE(doc.ok());
  return std::move(doc).value();
}

// Overwrites one float component of an accessor (tightly packed, from its bufferView's start).
inline void set_stage_float(TestGltf& g, int accessor, size_t component, float value) {
  const size_t offset =
      g.doc["bufferViews"][g.doc["accessors"][accessor]["bufferView"].get<int>()]["byteOffset"].get<size_t>();
  std::memcpy(g.bin.data() + offset + component * 4, &value, 4);
}

}  // namespace tangible::test
