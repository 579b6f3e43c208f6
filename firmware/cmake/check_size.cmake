# cmake -DSIZE=arm-none-eabi-size -DELF=x.elf -DFLASH_MAX=32768 -DRAM_MAX=6144 -P check_size.cmake
# Size report of the STM32F051 image: flash = everything placed in flash (vectors, code, constants, the
# .data initialisers, the config page), RAM = .data + .bss + the reserved stack. Fails over budget.
execute_process(COMMAND ${SIZE} -A -d ${ELF} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "size report: ${SIZE} failed on ${ELF}")
endif()
set(flash 0)
set(ram 0)
string(REPLACE "\n" ";" lines "${out}")
foreach(line IN LISTS lines)
  if(line MATCHES "^([.A-Za-z_][^ ]*) +([0-9]+) +([0-9]+)")
    set(name ${CMAKE_MATCH_1})
    set(size ${CMAKE_MATCH_2})
    set(addr ${CMAKE_MATCH_3})
    if(addr GREATER_EQUAL 134217728 AND addr LESS 134283264)      # 0x08000000 .. 0x08010000
      math(EXPR flash "${flash} + ${size}")
    elseif(addr GREATER_EQUAL 536870912 AND addr LESS 536879104)  # 0x20000000 .. 0x20002000
      math(EXPR ram "${ram} + ${size}")
      if(name STREQUAL ".data")
        math(EXPR flash "${flash} + ${size}")
      endif()
    endif()
  endif()
endforeach()
message(STATUS "STM32F051 image ${ELF}: flash ${flash} / ${FLASH_MAX} bytes, RAM ${ram} / ${RAM_MAX} bytes (stack included)")
if(flash GREATER FLASH_MAX OR ram GREATER RAM_MAX)
  message(FATAL_ERROR "STM32F051 image over budget: flash ${flash} (max ${FLASH_MAX}), RAM ${ram} (max ${RAM_MAX})")
endif()
