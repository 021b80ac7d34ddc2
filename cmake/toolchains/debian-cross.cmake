# What the Debian cross toolchain files share: set LRC_CROSS_TRIPLE (the GNU triple
# of Debian's cross compiler, e.g. aarch64-linux-gnu), CMAKE_SYSTEM_PROCESSOR and
# LRC_CROSS_QEMU (the qemu-user binary) first, then include this. Libraries and
# headers come from the target's tree /usr/<triple>; test executables run under
# qemu-user through CMAKE_CROSSCOMPILING_EMULATOR, so `ctest` works unchanged.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${LRC_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${LRC_CROSS_TRIPLE}-g++)
set(CMAKE_FIND_ROOT_PATH /usr/${LRC_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR ${LRC_CROSS_QEMU} -L /usr/${LRC_CROSS_TRIPLE})
