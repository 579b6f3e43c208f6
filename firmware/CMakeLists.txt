# firmware: the parts' firmware. Portable C part logic + protocol, a host board (used by the simulator in
# hw/) and the STM32F051 board (cross-built with arm-none-eabi-gcc).
