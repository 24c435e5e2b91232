# Shared part of the cross toolchain files: included after MOCAP_CROSS_TRIPLE and MOCAP_QEMU_NAME are
# set. Target libraries come from one of two places:
#   - MOCAP_SYSROOT: a Debian tree for the target made by scripts/make-sysroot (what the presets
#     and CI use: it holds every -dev package, OpenCV videoio/imgcodecs included);
#   - empty: Debian multiarch on the build machine (`dpkg --add-architecture arm64` and
#     `apt-get install libfoo-dev:arm64`), which cannot hold OpenCV videoio/imgcodecs beside the
#     host's.
set(CMAKE_SYSTEM_NAME Linux)

set(MOCAP_CPU_TUNE "" CACHE STRING
    "-mcpu value: cortex-a72 (Pi 4), cortex-a76 (Pi 5); empty for the Debian baseline")
set(MOCAP_SYSROOT "" CACHE PATH "Debian tree for the target (scripts/make-sysroot); empty: multiarch")
# try_compile projects see only these of our cache variables.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES MOCAP_CPU_TUNE MOCAP_SYSROOT)

set(CMAKE_C_COMPILER ${MOCAP_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${MOCAP_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${MOCAP_CROSS_TRIPLE})

if(MOCAP_SYSROOT)
  if(NOT EXISTS ${MOCAP_SYSROOT}/usr/include)
    message(FATAL_ERROR "MOCAP_SYSROOT=${MOCAP_SYSROOT} is not a target tree; make it with "
                        "scripts/make-sysroot")
  endif()
  set(CMAKE_SYSROOT ${MOCAP_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH ${MOCAP_SYSROOT})
  set(ENV{PKG_CONFIG_SYSROOT_DIR} ${MOCAP_SYSROOT})
  set(ENV{PKG_CONFIG_LIBDIR}
      "${MOCAP_SYSROOT}/usr/lib/${MOCAP_CROSS_TRIPLE}/pkgconfig:${MOCAP_SYSROOT}/usr/share/pkgconfig")
else()
  # Multiarch: target libraries sit in /usr/lib/<triple>, which CMake searches through
  # CMAKE_LIBRARY_ARCHITECTURE; the host's /usr/lib/x86_64-linux-gnu is not.
  set(CMAKE_FIND_ROOT_PATH /usr/${MOCAP_CROSS_TRIPLE} /)
  unset(ENV{PKG_CONFIG_SYSROOT_DIR})
  set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${MOCAP_CROSS_TRIPLE}/pkgconfig:/usr/share/pkgconfig")
endif()
# Programs (code generators, protoc, ...) run on the host; everything else comes from the target.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Lets ctest and gtest_discover_tests run target binaries on the host under user-mode QEMU
# (Debian's qemu-user). With a sysroot, -L points QEMU's loader at it; with multiarch the target's
# ld.so and libraries are at their usual paths, and `-L /usr/<triple>` would hang (the cross
# toolchain's ld.so beside the multiarch libc), so QEMU runs without -L.
find_program(MOCAP_QEMU NAMES ${MOCAP_QEMU_NAME} ${MOCAP_QEMU_NAME}-static NO_CMAKE_FIND_ROOT_PATH)
if(MOCAP_QEMU AND MOCAP_SYSROOT)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${MOCAP_QEMU} -L ${MOCAP_SYSROOT})
elseif(MOCAP_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${MOCAP_QEMU})
endif()
