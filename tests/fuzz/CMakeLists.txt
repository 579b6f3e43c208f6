# libFuzzer harness for the glTF importer (needs clang; configure with -DTANGIBLE_FUZZ=ON and
# CMAKE_CXX_COMPILER=clang++). The importer's own sources are compiled here again with coverage
# instrumentation and ASan + UBSan, so the harness does not depend on the rest of tangible_io building with
# clang. Run: build/tests/fuzz/fuzz_gltf_import -dict=tests/fuzz/gltf.dict CORPUS_DIR SEED_DIRS...
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TANGIBLE_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++); the fuzz targets are not built")
  return()
endif()
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
set(src ${PROJECT_SOURCE_DIR})
add_executable(fuzz_gltf_import
  gltf_import_fuzzer.cpp
  ${src}/io/gltf_import.cpp ${src}/io/gltf_document.cpp ${src}/io/gltf_schema.cpp ${src}/io/gltf_accessor.cpp
  ${src}/io/gltf_validate.cpp ${src}/io/gltf_skeleton.cpp ${src}/io/gltf_mesh.cpp ${src}/io/gltf_skin_weights.cpp
  ${src}/io/gltf_clips.cpp ${src}/io/gltf_compression.cpp ${src}/io/draco_decode.cpp ${src}/io/meshopt_decode.cpp
  ${src}/io/gltf_material.cpp ${src}/io/gltf_primitive_look.cpp
  ${src}/core/rig/transform.cpp ${src}/core/rig/skeleton.cpp ${src}/core/rig/forward_kinematics.cpp
  ${src}/core/rig/clip_sampling.cpp ${src}/core/rig/sample_poses.cpp)
target_include_directories(fuzz_gltf_import PRIVATE ${src})
target_compile_options(fuzz_gltf_import PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(fuzz_gltf_import PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_gltf_import PRIVATE Eigen3::Eigen TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
  draco::draco meshoptimizer::meshoptimizer PkgConfig::STB)
