# Tests mirror the modules: tests/<module>/*.cpp build one Catch2 executable per module.
find_package(Catch2 2 REQUIRED)
include(Catch)

set(TANGIBLE_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "Third-party test corpus")
get_filename_component(TANGIBLE_CORPUS_DIR "${TANGIBLE_CORPUS_DIR}" ABSOLUTE)
set(TANGIBLE_SHARED_TOOLS_DIR "${PROJECT_SOURCE_DIR}/../shared/tools")
get_filename_component(TANGIBLE_SHARED_TOOLS_DIR "${TANGIBLE_SHARED_TOOLS_DIR}" ABSOLUTE)
if(NOT EXISTS "${TANGIBLE_CORPUS_DIR}/README.md")
  message(STATUS "Corpus ${TANGIBLE_CORPUS_DIR} absent: tests tagged [corpus] will report themselves skipped")
endif()

add_library(tangible_test_main STATIC catch_main.cpp)
target_link_libraries(tangible_test_main PUBLIC Catch2::Catch2)
if(TANGIBLE_SANITIZE)
  # Catch2's implementation is not what the sanitizers are here to check, and instrumented it is the costliest
  # file of the sanitized build.
  target_compile_options(tangible_test_main PRIVATE -fno-sanitize=all)
endif()
target_include_directories(tangible_test_main PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tangible_test_main PUBLIC
  TANGIBLE_CORPUS_DIR="${TANGIBLE_CORPUS_DIR}"
  TANGIBLE_SHARED_TOOLS_DIR="${TANGIBLE_SHARED_TOOLS_DIR}"
  TANGIBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANGIBLE_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The Catch2 test spec every module's tests are registered with: all of them, or in the sanitized build all
# but those tagged [release].
set(TANGIBLE_TEST_SPEC "")
if(TANGIBLE_SANITIZE)
  set(TANGIBLE_TEST_SPEC "~[release]")
endif()

# tangible_add_test_module(<module> <libraries...>): one executable from tests/<module>/*.cpp.
function(tangible_add_test_module module)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE tangible_test_main ${ARGN})
  # Catch2's single header, Eigen and nlohmann's JSON are in almost every test file: parsed once per module
  # instead of once per file.
  target_precompile_headers(test_${module} PRIVATE <catch2/catch.hpp> <Eigen/Core> <Eigen/Geometry>
                            <nlohmann/json.hpp> <string> <vector> <filesystem>)
  # Unity-built like the modules (TANGIBLE_UNITY_BUILD): two thirds of a test file's compile time is
  # instantiating and generating the same Catch2 / Eigen / JSON templates as its neighbours. So helpers at file
  # scope (also in anonymous namespaces) must be unique within a module; shared ones live in tests/*.h.
  set_target_properties(test_${module} PROPERTIES UNITY_BUILD ${TANGIBLE_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
  # Every test of the binary is registered (none filtered), so that tests/check_test_count.py can compare
  # what ctest ran with what the binary holds; a test that skips prints the marker of test_support.h.
  # Tests tagged [release] check algorithm results on corpus-sized data (minutes under the sanitizers, and
  # nothing there that the smaller tests do not run through): the sanitized build leaves them to the Release
  # suite, and build.sh gives tests/check_test_count.py the same spec (TANGIBLE_TEST_SPEC).
  catch_discover_tests(test_${module} TEST_PREFIX "${module}/" TEST_SPEC ${TANGIBLE_TEST_SPEC}
                       PROPERTIES ENVIRONMENT "TANGIBLE_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
                                  SKIP_REGULAR_EXPRESSION "TANGIBLE-TEST-SKIPPED")
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
tangible_add_test_module(core tangible_core)
tangible_add_test_module(io tangible_io)
tangible_add_test_module(hw tangible_hw)
tangible_add_test_module(render tangible_render tangible_io)
if(TANGIBLE_BUILD_APP)
  tangible_add_test_module(app tangible_io tangible_render tangible_hw)
endif()
if(TARGET test_app AND TARGET tangible_generate)
  add_dependencies(test_app tangible_generate)  # tests/app/demo_assets.cpp runs the generator
endif()
if(TARGET test_app AND TARGET tangible)
  add_dependencies(test_app tangible)  # tests/app/window_screenshot.cpp and others run the executable
endif()
if(TANGIBLE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The README's two commands in their order leave the tests enabled (issue 13: the demo's cached
# BUILD_TESTING=OFF once survived into the test mode, and ctest then found no tests).
add_test(NAME build/demo_then_test_enables_tests
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/demo_then_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/tmp/demo_then_test_build)
set_tests_properties(build/demo_then_test_enables_tests PROPERTIES LABELS "nosan" TIMEOUT 300)

# The module arrows of docs/architecture.md, checked on the includes.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME build/module_layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/build/module_layering.py
                                           ${PROJECT_SOURCE_DIR})
set_tests_properties(build/module_layering PROPERTIES LABELS "nosan" TIMEOUT 60)

# Issue 25's bars on app/ (file and function sizes; no ImGui, GLFW or GL under app/model/).
add_test(NAME build/app_size_bars COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/build/app_size_bars.py
                                         ${PROJECT_SOURCE_DIR})
set_tests_properties(build/app_size_bars PROPERTIES LABELS "nosan" TIMEOUT 60)

# The window's state logic and the application model (app/model/), tested without a window
# (tests/app/window_state.cpp, tests/app/model_*.cpp).
if(TARGET test_app)
  file(GLOB TANGIBLE_APP_MODEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/model/*.cpp)
  target_sources(test_app PRIVATE ${TANGIBLE_APP_MODEL_SOURCES}
    ${PROJECT_SOURCE_DIR}/app/gui/unsaved_work.cpp ${PROJECT_SOURCE_DIR}/app/gui/reduction_progress_view.cpp
    ${PROJECT_SOURCE_DIR}/app/part_names.cpp ${PROJECT_SOURCE_DIR}/app/output_location.cpp
    ${PROJECT_SOURCE_DIR}/app/assets_dir.cpp ${PROJECT_SOURCE_DIR}/app/ui_font_file.cpp
    ${PROJECT_SOURCE_DIR}/app/caption_text.cpp
    ${PROJECT_SOURCE_DIR}/app/gui/blend_shape_control.cpp)
  target_compile_definitions(test_app PRIVATE TANGIBLE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()

# An installed copy (issue 30): cmake --install into a scratch prefix, moved, run with the trees hidden; and
# its desktop files validated (tests/build/installed_copy.sh). The man page is part of the install.
if(TARGET tangible)
  foreach(mode run validate)
    add_test(NAME build/installed_copy_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/installed_copy.sh ${mode} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
    # RESOURCE_LOCK: both write the build folder's install_manifest.txt.
    set_tests_properties(build/installed_copy_${mode} PROPERTIES LABELS "nosan" TIMEOUT 600 RESOURCE_LOCK tangible_install
                         SKIP_REGULAR_EXPRESSION "TANGIBLE-TEST-SKIPPED")
  endforeach()
  if(TARGET test_app AND TARGET tangible_man)
    add_dependencies(test_app tangible_man)  # so that building the app's tests makes everything installed
  endif()
endif()
