# Cross toolchain for 64-bit Raspberry Pi OS (Pi 4/5 class boards) with Debian's aarch64-linux-gnu-g++
# (crossbuild-essential-arm64). The presets use it (`cmake --preset aarch64-release`); by hand:
#
#   scripts/make-sysroot arm64 build/sysroot/arm64
#   cmake -S . -B build/pi64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake \
#         -DMOCAP_SYSROOT=$PWD/build/sysroot/arm64 -DMOCAP_CPU_TUNE=cortex-a76
#
# MOCAP_CPU_TUNE: cortex-a72 (Pi 4) or cortex-a76 (Pi 5) tunes for that core; binaries built so may
# not run on the other board. Empty (the default, and the Debian package) targets any armv8-a.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(MOCAP_CROSS_TRIPLE aarch64-linux-gnu)
set(MOCAP_QEMU_NAME qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/cross-common.cmake)

if(MOCAP_CPU_TUNE)
  # set, not append: CMake reads a toolchain file more than once.
  set(CMAKE_C_FLAGS_INIT "-mcpu=${MOCAP_CPU_TUNE}")
  set(CMAKE_CXX_FLAGS_INIT "-mcpu=${MOCAP_CPU_TUNE}")
endif()
