# hw: serial link, protocol decoding, topology tracking, device simulator. The wire format comes from
# firmware/protocol (the single source of truth).
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
file(GLOB TANGIBLE_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tangible_hw STATIC ${TANGIBLE_HW_SOURCES} ${PROJECT_SOURCE_DIR}/core/result.h)
target_include_directories(tangible_hw PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tangible_hw PUBLIC tangible_core Threads::Threads PRIVATE PkgConfig::SERIALPORT)
# Defined in firmware/ (added after hw/ at the top level; CMake resolves the name at generate time).
target_link_libraries(tangible_hw PUBLIC tangible_firmware_host)
