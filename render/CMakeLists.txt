# render: OpenGL 3.3 core drawing into any current context; offscreen contexts from EGL (surfaceless).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glm REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
file(GLOB TANGIBLE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tangible_render STATIC ${TANGIBLE_RENDER_SOURCES} ${PROJECT_SOURCE_DIR}/core/common/result.h)
target_include_directories(tangible_render PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(tangible_render PUBLIC GL_GLEXT_PROTOTYPES)
target_link_libraries(tangible_render PUBLIC tangible_core OpenGL::OpenGL OpenGL::EGL glm::glm PkgConfig::STB)
