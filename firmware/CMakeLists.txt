# firmware: the parts' firmware. Portable C part logic + protocol, a host board (used by the simulator in
# hw/) and the STM32F051 board (cross-built with arm-none-eabi-gcc).
set(TANGIBLE_FW_PORTABLE
    ${CMAKE_CURRENT_SOURCE_DIR}/protocol/tg_crc.c
    ${CMAKE_CURRENT_SOURCE_DIR}/protocol/tg_cobs.c
    ${CMAKE_CURRENT_SOURCE_DIR}/protocol/tg_protocol.c
    ${CMAKE_CURRENT_SOURCE_DIR}/part/tg_queue.c
    ${CMAKE_CURRENT_SOURCE_DIR}/part/tg_part.c)

# Host board: the very same part logic, linked into the simulator (hw/).
add_library(tangible_firmware_host STATIC ${TANGIBLE_FW_PORTABLE}
            ${CMAKE_CURRENT_SOURCE_DIR}/board/host/tg_host_board.c)
target_include_directories(tangible_firmware_host PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(tangible_firmware_host PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
