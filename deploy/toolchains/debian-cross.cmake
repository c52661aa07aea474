# Shared part of the Debian cross toolchains (armhf.cmake, arm64.cmake set ETDE_TARGET_TRIPLET
# and include this). Debian's cross compiler <triplet>-gcc/g++ (crossbuild-essential-<arch>)
# compiles against a target sysroot made by `tools/etde sysroot --target <arch>` (mmdebstrap
# of the target's -dev packages, deploy/README.md "Building for the PIG computer"): multiarch
# on the build host itself conflicts with libpcl-dev and cyclonedds-tools.
#
#   ETDE_SYSROOT      the target root (default /var/cache/etde/sysroot-<arch>)
#   ETDE_HOST_IDLC    Cyclone's IDL compiler on the host (default: idlc on the host's PATH)
#   ETDE_QEMU         the user-mode emulator the tests run under (default qemu-<cpu>)
if(NOT ETDE_TARGET_TRIPLET OR NOT ETDE_TARGET_ARCH OR NOT ETDE_TARGET_QEMU_CPU)
  message(FATAL_ERROR "debian-cross.cmake is included by deploy/toolchains/armhf.cmake or "
                      "arm64.cmake, which set ETDE_TARGET_TRIPLET/ARCH/QEMU_CPU; use one of those")
endif()

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${ETDE_TARGET_PROCESSOR})
set(CMAKE_LIBRARY_ARCHITECTURE ${ETDE_TARGET_TRIPLET})

if(NOT DEFINED ETDE_SYSROOT)
  set(ETDE_SYSROOT /var/cache/etde/sysroot-${ETDE_TARGET_ARCH})
endif()
set(ETDE_SYSROOT ${ETDE_SYSROOT} CACHE PATH "Target sysroot (tools/etde sysroot makes it)")
if(NOT EXISTS ${ETDE_SYSROOT}/usr/include/${ETDE_TARGET_TRIPLET})
  message(FATAL_ERROR "no ${ETDE_TARGET_ARCH} sysroot at ${ETDE_SYSROOT}: run "
                      "'tools/etde sysroot --target ${ETDE_TARGET_ARCH}' (or set ETDE_SYSROOT)")
endif()
set(CMAKE_SYSROOT ${ETDE_SYSROOT})

find_program(ETDE_CROSS_CC ${ETDE_TARGET_TRIPLET}-gcc)
find_program(ETDE_CROSS_CXX ${ETDE_TARGET_TRIPLET}-g++)
if(NOT ETDE_CROSS_CC OR NOT ETDE_CROSS_CXX)
  message(FATAL_ERROR "${ETDE_TARGET_TRIPLET}-g++ not found: install Debian's "
                      "crossbuild-essential-${ETDE_TARGET_ARCH} (tools/etde setup does)")
endif()
set(CMAKE_C_COMPILER ${ETDE_CROSS_CC})
set(CMAKE_CXX_COMPILER ${ETDE_CROSS_CXX})

# Libraries, headers and CMake packages from the sysroot only; programs from the host.
set(CMAKE_FIND_ROOT_PATH ${ETDE_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (used by some of the packages' CMake files) for the target's .pc files.
set(ENV{PKG_CONFIG_SYSROOT_DIR} ${ETDE_SYSROOT})
set(ENV{PKG_CONFIG_LIBDIR}
    "${ETDE_SYSROOT}/usr/lib/${ETDE_TARGET_TRIPLET}/pkgconfig:${ETDE_SYSROOT}/usr/share/pkgconfig")
unset(ENV{PKG_CONFIG_PATH})

# The IDL compiler runs on the host (Cyclone's idlc_generate looks for `idlc` with
# NO_CMAKE_FIND_ROOT_PATH when cross compiling; _idlc_executable is the variable it caches).
if(NOT DEFINED ETDE_HOST_IDLC)
  find_program(ETDE_HOST_IDLC idlc NO_CMAKE_FIND_ROOT_PATH)
endif()
if(NOT ETDE_HOST_IDLC)
  message(FATAL_ERROR "the host's idlc was not found: install cyclonedds-tools (tools/etde setup)")
endif()
get_filename_component(_etde_idlc_dir ${ETDE_HOST_IDLC} DIRECTORY)
list(APPEND CMAKE_PROGRAM_PATH ${_etde_idlc_dir})
set(_idlc_executable ${ETDE_HOST_IDLC} CACHE FILEPATH "Host idlc (cross build)")

# Tests and add_custom_command run target programs under qemu-user with the sysroot's loader.
if(NOT DEFINED ETDE_QEMU)
  find_program(ETDE_QEMU qemu-${ETDE_TARGET_QEMU_CPU} NO_CMAKE_FIND_ROOT_PATH)
endif()
if(ETDE_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${ETDE_QEMU} -L ${ETDE_SYSROOT})
endif()

# Same arithmetic as x86: no fused multiply-add contraction (GCC contracts a*b+c into one
# rounding on ARM by default; x86-64 without -mfma cannot), and Eigen must not pick its FMA
# paths either. docs/results.md, "ARM targets", gives the differences this removes.
set(ETDE_TARGET_FLAGS "-ffp-contract=off -U__ARM_FEATURE_FMA")
set(CMAKE_C_FLAGS_INIT "${ETDE_TARGET_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${ETDE_TARGET_FLAGS}")
