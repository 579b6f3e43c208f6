# Tangible: a tangible controller for rigged glTF characters.
# Modules (one-way dependencies): core <- io, render, hw <- app. See docs/architecture.md.
cmake_minimum_required(VERSION 3.25)
project(Tangible VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set_property(GLOBAL PROPERTY USE_FOLDERS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TANGIBLE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TANGIBLE_BUILD_APP "Build the tangible application" ON)
option(TANGIBLE_BUILD_BENCH "Build the benchmarks" ON)
option(TANGIBLE_BUILD_FIRMWARE "Cross-build the STM32F051 firmware (needs arm-none-eabi-gcc)" ON)
option(TANGIBLE_FUZZ "Build libFuzzer targets (needs clang and TANGIBLE_SANITIZE)" OFF)
# Unity build of the libraries, the app, the generator and the tests: each batch of sources compiles
# as one translation unit, so the heavy Eigen / JSON / CLI11 instantiations are compiled once per batch
# instead of once per file (a clean build costs less than half the CPU). build.sh turns it on; it is off by
# default so that an edit recompiles one file. Names at file scope (also in anonymous namespaces) must
# therefore be unique within a module.
option(TANGIBLE_UNITY_BUILD "Compile the modules' sources in batches (unity build)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(TANGIBLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TANGIBLE_FUZZ)
  # The libFuzzer harnesses link the sanitized libraries of this build, which carry libFuzzer's coverage
  # instrumentation (fuzzer-no-link); the tests of the same build link them as well (the sanitizer runtime
  # provides the coverage hooks outside a fuzzer). One sanitized build serves the tests and the fuzzers.
  if(NOT TANGIBLE_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TANGIBLE_FUZZ needs clang and TANGIBLE_SANITIZE=ON (the asan preset sets both)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# CTest must come before CGAL (CGAL otherwise forces BUILD_TESTING=OFF).
include(CTest)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
find_package(Threads REQUIRED)

set(CMAKE_UNITY_BUILD ${TANGIBLE_UNITY_BUILD})
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(hw)
add_subdirectory(render)
add_subdirectory(firmware)
if(TANGIBLE_BUILD_APP)
  add_subdirectory(app)
endif()
add_subdirectory(assets)
set(CMAKE_UNITY_BUILD OFF)  # tests/CMakeLists.txt sets it per test module
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(TANGIBLE_FUZZ)
  add_subdirectory(tests/fuzz)  # libFuzzer harnesses (clang); hw/ defines its own fuzz_decoder
endif()
