# Cross build for 32-bit ARM Linux, hard float (Debian armhf), with Debian's cross
# compiler (g++-arm-linux-gnueabihf); tests run under qemu-arm (qemu-user).
# scripts/cross-arm.sh uses this file.
#   cmake -S . -B build-armhf -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-linux-gnueabihf.cmake
# The compiler's defaults are Debian armhf's baseline, -march=armv7-a -mfpu=vfpv3-d16:
# no NEON, so the solve uses its portable scalar kernel. A board with NEON adds
# -DCMAKE_CXX_FLAGS=-mfpu=neon to get the NEON kernel instead.
set(LRC_CROSS_TRIPLE arm-linux-gnueabihf)
set(LRC_CROSS_QEMU qemu-arm)
set(CMAKE_SYSTEM_PROCESSOR arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
