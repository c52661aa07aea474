# Cross toolchain for Debian armhf (32-bit ARMv7, hard float: the paper's Zynq Cortex-A9).
#   tools/etde build --target armhf   (or cmake -DCMAKE_TOOLCHAIN_FILE=deploy/toolchains/armhf.cmake)
set(ETDE_TARGET_ARCH armhf)
set(ETDE_TARGET_TRIPLET arm-linux-gnueabihf)
set(ETDE_TARGET_PROCESSOR arm)
set(ETDE_TARGET_QEMU_CPU arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
