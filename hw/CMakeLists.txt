# hw: serial link, protocol decoding, topology tracking, device simulator. The wire format comes from
# firmware/protocol (the single source of truth).
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
file(GLOB TANGIBLE_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tangible_hw STATIC ${TANGIBLE_HW_SOURCES} ${PROJECT_SOURCE_DIR}/core/common/result.h)
# <asm/termbits.h> (termios2) clashes with <termios.h>: never batched with the other sources.
set_source_files_properties(custom_baud.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(tangible_hw PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tangible_hw PUBLIC tangible_core Threads::Threads PRIVATE PkgConfig::SERIALPORT)
# Defined in firmware/ (added after hw/ at the top level; CMake resolves the name at generate time).
target_link_libraries(tangible_hw PUBLIC tangible_firmware_host)

# libFuzzer harness of the decoder, in the sanitized build (preset asan: clang, TANGIBLE_FUZZ=ON), linked with
# the library it fuzzes (compiled there with ASan, UBSan and libFuzzer's coverage instrumentation).
if(TANGIBLE_FUZZ)
  add_executable(fuzz_decoder ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_decoder.cpp)
  target_link_libraries(fuzz_decoder PRIVATE tangible_hw)
  target_link_options(fuzz_decoder PRIVATE -fsanitize=fuzzer)
endif()
