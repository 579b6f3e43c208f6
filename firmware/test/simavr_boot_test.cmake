# Included by firmware/CMakeLists.txt where simavr is found: the DIY part's boot test (issue 31).
# firmware/simavr_boot: the ISP-flashed part (no bootloader) attaches within the stated times while its
# parent polls. firmware/simavr_boot_stk500v2_hangs: with Arduino's Mega bootloader (Debian package
# arduino-core-avr) neither a hot-plugged child nor the base part attaches (a negative check that asserts
# the hang and that the bootloader does start the application when its inlet is silent).
add_executable(tangible_simavr_boot_test ${fw}/test/simavr_boot_test.cpp)
target_include_directories(tangible_simavr_boot_test PRIVATE ${TANGIBLE_SIMAVR_INCLUDE})
target_link_libraries(tangible_simavr_boot_test PRIVATE tangible_hw ${TANGIBLE_SIMAVR_LIB} ${TANGIBLE_LIBELF})
add_dependencies(tangible_simavr_boot_test tangible_firmware_avr)
add_test(NAME firmware/simavr_boot COMMAND timeout 60 $<TARGET_FILE:tangible_simavr_boot_test> ${avr_elf})
set_tests_properties(firmware/simavr_boot PROPERTIES LABELS "firmware;nosan" TIMEOUT 90 FAIL_REGULAR_EXPRESSION
                     "FAIL")
find_file(TANGIBLE_STK500V2_HEX stk500boot_v2_mega2560.hex
          PATHS /usr/share/arduino/hardware/arduino/avr/bootloaders/stk500v2 NO_DEFAULT_PATH)
if(TANGIBLE_STK500V2_HEX)
  add_test(NAME firmware/simavr_boot_stk500v2_hangs
           COMMAND timeout 120 $<TARGET_FILE:tangible_simavr_boot_test> ${avr_elf} --stk500v2
                   ${TANGIBLE_STK500V2_HEX})
  set_tests_properties(firmware/simavr_boot_stk500v2_hangs PROPERTIES LABELS "firmware;nosan" TIMEOUT 180
                       FAIL_REGULAR_EXPRESSION "FAIL")
else()
  add_test(NAME firmware/simavr_boot_stk500v2_hangs
           COMMAND ${CMAKE_COMMAND} -E echo
                   "TANGIBLE-TEST-SKIPPED: stk500boot_v2_mega2560.hex (arduino-core-avr) not found; ./build.sh installs it")
  set_tests_properties(firmware/simavr_boot_stk500v2_hangs PROPERTIES LABELS "firmware;nosan"
                       SKIP_REGULAR_EXPRESSION "TANGIBLE-TEST-SKIPPED")
endif()
