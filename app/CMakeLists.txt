# app: the tangible executable (command line and the ImGui window). The only place that prints and exits.
find_package(CLI11 REQUIRED)
file(GLOB TANGIBLE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
add_executable(tangible ${TANGIBLE_APP_SOURCES})
target_include_directories(tangible PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tangible PRIVATE tangible_core tangible_io tangible_render tangible_hw CLI11::CLI11)
# The window: GLFW + Dear ImGui (Debian's libimgui has its GLFW and OpenGL3 backends compiled in).
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
target_link_libraries(tangible PRIVATE glfw PkgConfig::IMGUI)
target_compile_definitions(tangible PRIVATE TANGIBLE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
# cmake --install: PREFIX/bin/tangible (it finds PREFIX/share/tangible relative to itself, app/assets_dir.cpp).
include(GNUInstallDirs)
install(TARGETS tangible RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
