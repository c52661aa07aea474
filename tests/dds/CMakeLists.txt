# DDS component tests: conversions and coordination (fast units), then the multi-process
# integration tests (label dds, run serially: they time frames on a shared machine).
etde_add_test(test_dds_convert SOURCES convert_test.cc LIBS etde_dds LABELS dds)
etde_add_test(test_dds_report_assembler SOURCES report_assembler_test.cc LIBS etde_dds LABELS dds)
etde_add_test(test_dds_shared_memory SOURCES shared_memory_test.cc LIBS etde_dds LABELS dds)
etde_add_test(test_dds_domain_claim SOURCES domain_claim_test.cc LIBS etde_dds LABELS dds)

# The on-board build (ETDE_ONBOARD_ONLY) stops here: the multi-process tests start the x86
# component set; tests/cross runs the target's etde-pose against it instead.
if(ETDE_ONBOARD_ONLY)
  return()
endif()

add_library(etde_dds_test_harness STATIC harness.cc)
target_include_directories(etde_dds_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(etde_dds_test_harness PUBLIC etde_dds PRIVATE etde_process etde_warnings)
target_compile_definitions(etde_dds_test_harness PRIVATE
  ETDE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  ETDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ETDE_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")

# Multi-process tests: each uses its own domain id and the loopback profile, starts and stops
# every process it needs. RUN_SERIAL: they time frames and processes on a shared machine.
function(etde_dds_integration_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE etde_dds_test_harness ${ARGN} GTest::gtest
                        GTest::gtest_main etde_warnings)
  add_dependencies(${name} etde-camera etde-pose etde-elbow etde-tee etde-monitor etde-sim
                   etde-offline)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS dds RUN_SERIAL TRUE TIMEOUT 120)
endfunction()
# The same tests again on another transport (ETDE_TEST_TRANSPORT, harness.h), named
# "<transport>.<Suite>.<Test>", label shm (one label: a list does not survive PROPERTIES). Each
# starts its own RouDi, stopped once the test process has exited; iceoryx 2.0's is one per
# machine (/tmp/roudi, /dev/shm/iceoryx_mgmt), hence RESOURCE_LOCK roudi.
function(etde_dds_transport_variant name transport)
  gtest_discover_tests(${name} TEST_PREFIX "${transport}." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS shm RUN_SERIAL TRUE TIMEOUT 120
                       ENVIRONMENT ETDE_TEST_TRANSPORT=${transport} RESOURCE_LOCK roudi)
endfunction()
etde_dds_integration_test(test_dds_pipeline pipeline_equality_test.cc etde_report_json)
etde_dds_transport_variant(test_dds_pipeline shm)
etde_dds_transport_variant(test_dds_pipeline shm-no-roudi)
etde_dds_integration_test(test_dds_faults fault_test.cc)
etde_dds_transport_variant(test_dds_faults shm)
etde_dds_integration_test(test_dds_incompatible_qos incompatible_qos_test.cc)
etde_dds_integration_test(test_dds_preview preview_test.cc etde_report_json)
