# io: file formats. glTF import/export (tinygltf, only in this module), plan/kit/project JSON.
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(draco CONFIG REQUIRED)  # io/draco_decode.cpp only
find_package(meshoptimizer CONFIG REQUIRED)  # io/meshopt_decode.cpp only
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)  # stb_image decodes textures (io/gltf_material.cpp)
file(GLOB TANGIBLE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tangible_io STATIC ${TANGIBLE_IO_SOURCES} ${PROJECT_SOURCE_DIR}/core/common/result.h)
target_include_directories(tangible_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tangible_io PUBLIC tangible_core PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::STB
  draco::draco meshoptimizer::meshoptimizer)
# Each decoder library in its own translation unit, outside the unity batches.
set_source_files_properties(draco_decode.cpp meshopt_decode.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
