# Cross toolchain for 32-bit Raspberry Pi OS (armhf) with Debian's arm-linux-gnueabihf-g++
# (crossbuild-essential-armhf). The presets use it (`cmake --preset armhf-release`); by hand:
#
#   scripts/make-sysroot armhf build/sysroot/armhf
#   cmake -S . -B build/pi32 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-linux-gnueabihf.cmake \
#         -DMOCAP_SYSROOT=$PWD/build/sysroot/armhf -DMOCAP_CPU_TUNE=cortex-a72
#
# Empty MOCAP_CPU_TUNE builds for Debian's armhf baseline (armv7-a, VFPv3-D16), which any Pi runs.
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(MOCAP_CROSS_TRIPLE arm-linux-gnueabihf)
set(MOCAP_QEMU_NAME qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/cross-common.cmake)

if(MOCAP_CPU_TUNE)
  # set, not append: CMake reads a toolchain file more than once.
  # Debian armhf defaults to VFPv3-D16; name the FPU so that NEON is used on Cortex-A7x.
  set(CMAKE_C_FLAGS_INIT "-mcpu=${MOCAP_CPU_TUNE} -mfpu=neon-fp-armv8 -mfloat-abi=hard")
  set(CMAKE_CXX_FLAGS_INIT "-mcpu=${MOCAP_CPU_TUNE} -mfpu=neon-fp-armv8 -mfloat-abi=hard")
endif()
