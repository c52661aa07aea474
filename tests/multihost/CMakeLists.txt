# The pipeline across boards in network namespaces (deploy/netns-lab): label multihost, needs
# root; each test makes its own lab (namespace prefix) and domains. RUN_SERIAL: they time frames.
add_executable(test_multihost multihost_test.cc lab.cc)
target_link_libraries(test_multihost PRIVATE etde_dds_test_harness etde_test_packet_capture
                      etde_report_json GTest::gtest GTest::gtest_main etde_warnings)
add_dependencies(test_multihost etde-camera etde-pose etde-elbow etde-tee etde-monitor
                 etde-tether etde-deploy etde-sim etde-offline)
gtest_discover_tests(test_multihost DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS multihost RUN_SERIAL TRUE TIMEOUT 300)
