# The mps2-an386 board (QEMU: Cortex-M4F, CMSDK UART0, SysTick), read by hardware/firmware/CMakeLists.txt
# and by the top-level cmake/firmware.cmake (for the CPU flags of its toolchain check).
set(SMC_BOARD_CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
set(SMC_BOARD_LINKER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/mps2-an386.ld)
set(SMC_BOARD_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/startup.cpp
  ${CMAKE_CURRENT_LIST_DIR}/board.cpp
  ${CMAKE_CURRENT_LIST_DIR}/uart.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../../cortex_m/semihosting.cpp  # the command line, diagnostics and exit
)
