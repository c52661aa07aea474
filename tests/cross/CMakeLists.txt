# The mixed-architecture DDS test (issue 17): the target's etde-pose under qemu-user with the
# x86 camera, EDE, TDE, etde-sim and etde-offline. The x86 build builds the test driver (it links
# the x86 DDS harness); the target build (ETDE_ONBOARD_ONLY + a deploy/toolchains file) runs it,
# from ETDE_HOST_BIN_DIR, with its own etde-pose (label cross; tools/etde test --target runs it).
if(NOT ETDE_ONBOARD_ONLY)
  add_executable(test_cross_mixed_arch mixed_arch_test.cc)
  target_link_libraries(test_cross_mixed_arch PRIVATE etde_dds_test_harness etde_report_json
                        GTest::gtest GTest::gtest_main etde_warnings)
  add_dependencies(test_cross_mixed_arch etde-camera etde-pose etde-elbow etde-tee etde-sim
                   etde-offline)
  return()
endif()

if(NOT CMAKE_CROSSCOMPILING)
  return()  # an on-board build for the host itself has nothing to mix
endif()
if(NOT ETDE_HOST_BIN_DIR OR NOT ETDE_QEMU)
  message(WARNING "tests/cross: ETDE_HOST_BIN_DIR (the x86 build's bin/) or the emulator is not "
                  "set; the mixed-architecture test is left out (tools/etde test --target sets "
                  "both)")
  return()
endif()
add_test(NAME cross_mixed_arch_pose COMMAND ${ETDE_HOST_BIN_DIR}/test_cross_mixed_arch)
set_tests_properties(cross_mixed_arch_pose PROPERTIES
  LABELS "cross;dds" RUN_SERIAL TRUE TIMEOUT 300
  ENVIRONMENT "ETDE_TARGET_POSE=$<TARGET_FILE:etde-pose>;ETDE_TARGET_EMULATOR=${ETDE_QEMU} -L ${ETDE_SYSROOT};ETDE_TARGET_ARCH=${ETDE_TARGET_ARCH}")
