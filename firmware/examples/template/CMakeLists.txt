# A firmware project for the Gleanmer VP: copy this folder and build it with the SDK alone
# (docs/firmware.md "Your own firmware"):
#
#   cmake -S . -B build -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=<gleanmer build>/firmware/sdk/toolchain-rv32.cmake
#   cmake --build build
#   gleanmer-vp run --elf build/my_firmware.elf --scenario room --frames 2
#
# (installed: <prefix>/firmware/cmake/toolchain-rv32.cmake). The toolchain file brings the cross
# compiler flags and points find_package at the SDK next to it.
cmake_minimum_required(VERSION 3.20)
project(my_firmware C)

find_package(GleanmerFirmware REQUIRED)

gleanmer_add_firmware(my_firmware SOURCES main.c)
target_compile_options(my_firmware PRIVATE -O2 -Wall -Wextra -Werror)
