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

# libFuzzer harness of the decoder (needs clang): configure a separate build dir with
#   CC=clang CXX=clang++ cmake -DTANGIBLE_FUZZ=ON ...   and build the target fuzz_decoder.
if(TANGIBLE_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(fuzz_decoder ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_decoder.cpp
                   ${CMAKE_CURRENT_SOURCE_DIR}/frame_decoder.cpp ${CMAKE_CURRENT_SOURCE_DIR}/topology.cpp
                   ${CMAKE_CURRENT_SOURCE_DIR}/host_link.cpp ${PROJECT_SOURCE_DIR}/firmware/protocol/tg_crc.c
                   ${PROJECT_SOURCE_DIR}/firmware/protocol/tg_cobs.c ${PROJECT_SOURCE_DIR}/firmware/protocol/tg_protocol.c)
    target_include_directories(fuzz_decoder PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
    target_link_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    message(WARNING "TANGIBLE_FUZZ needs clang (libFuzzer); fuzz_decoder not built with ${CMAKE_CXX_COMPILER_ID}")
  endif()
endif()
