// The files of ../shared/corpus/bad-inputs and what each must give: one list for the importer's tests
// (tests/io/gltf_import_bad_inputs.cpp) and `tangible info`'s (tests/app/info_command.cpp).
#pragma once

namespace tangible::test {

// Files that must be refused: one clear line naming the file and the problem.
struct BadInput {
  const char* path;    // under corpus/bad-inputs
  const char* file;    // the name the message must start with
  const char* expect;  // a phrase the message must contain
};

inline constexpr BadInput kBadInputs[] = {
    {"RiggedFigure_glTF1/RiggedFigure.glb", "RiggedFigure.glb", "glTF 1.0) is not supported"},
    {"assimp_IndexOutOfRange/AllIndicesOutOfRange.gltf", "AllIndicesOutOfRange.gltf", "index 65535 at element 0 is out of range"},
    {"assimp_IndexOutOfRange/IndexOutOfRange.gltf", "IndexOutOfRange.gltf", "index 255 at element 0 is out of range"},
    {"assimp_MissingBin/BoxTextured.gltf", "BoxTextured.gltf", "cannot read \"BoxTextured0.bin\""},
    {"assimp_wrongTypes/badArray.gltf", "badArray.gltf", "meshes/0/primitives: expected a non-empty array, got object"},
    {"assimp_wrongTypes/badExtension.gltf", "badExtension.gltf", "KHR_texture_transform: expected an object, got string"},
    {"assimp_wrongTypes/badNumber.gltf", "badNumber.gltf", "materials/0/normalTexture: required property \"index\" is missing"},
    {"assimp_wrongTypes/badObject.gltf", "badObject.gltf", "materials/0/pbrMetallicRoughness: expected an object, got array"},
    {"assimp_wrongTypes/badString.gltf", "badString.gltf", "scenes/0/name: expected a string, got number 42"},
    {"assimp_wrongTypes/badUint.gltf", "badUint.gltf", "expected an index into textures, got number -1"},
};

// Files of bad-inputs that are valid and open: the compressed ones and the morph-only one are there for
// history only (issues 20 and 18: they were refused before Draco and meshopt were decoded and before blend
// shapes were read).
struct OpeningInput {
  const char* path;  // under corpus/bad-inputs
  const char* note;  // a phrase one of the import's notes must contain, or nullptr
};

inline constexpr OpeningInput kOpeningInputs[] = {
    // Morph targets and no skin: morph mode (issue 18; tests/io/gltf_morph_targets.cpp checks it in full).
    {"AnimatedMorphCube_noskin/AnimatedMorphCube.glb", "2 blend shapes on mesh AnimatedMorphCube"},
    {"CesiumMan_Draco/CesiumMan.gltf", "compressed with KHR_draco_mesh_compression"},
    {"QuaterniusDragon_meshopt/Dragon.glb", "compressed with EXT_meshopt_compression"},
    {"assimp_simple_skin/simple_skin.gltf", nullptr},  // the mesh node is the parent of its joints
};

}  // namespace tangible::test
