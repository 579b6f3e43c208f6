# io: file formats. glTF import/export (tinygltf, only in this module), plan/kit/project JSON.
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB TANGIBLE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tangible_io STATIC ${TANGIBLE_IO_SOURCES} ${PROJECT_SOURCE_DIR}/core/common/result.h)
target_include_directories(tangible_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tangible_io PUBLIC tangible_core PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
