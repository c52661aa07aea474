# Cross toolchain for Debian arm64 (64-bit ARMv8: current embedded boards).
#   tools/etde build --target arm64   (or cmake -DCMAKE_TOOLCHAIN_FILE=deploy/toolchains/arm64.cmake)
set(ETDE_TARGET_ARCH arm64)
set(ETDE_TARGET_TRIPLET aarch64-linux-gnu)
set(ETDE_TARGET_PROCESSOR aarch64)
set(ETDE_TARGET_QEMU_CPU aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
