# Cross build for 64-bit ARM Linux with Debian's cross compiler (g++-aarch64-linux-gnu);
# tests run under qemu-aarch64 (qemu-user). scripts/cross-arm.sh uses this file.
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
# AArch64 always has NEON (Advanced SIMD): the solve uses its NEON kernel.
set(LRC_CROSS_TRIPLE aarch64-linux-gnu)
set(LRC_CROSS_QEMU qemu-aarch64)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
