# DDS Security (issue 10, ctest -L security): the PKI of deploy/security/make-pki.sh with Cyclone's
# shipped plugins, on loopback. etde-security-probe: a participant that tries what an intruder
# would, with the identity its CYCLONEDDS_URI gives it.
find_program(OPENSSL openssl REQUIRED)
add_executable(etde-security-probe probe_main.cc)
target_link_libraries(etde-security-probe PRIVATE etde_dds CLI11::CLI11
                      nlohmann_json::nlohmann_json etde_warnings)

# What crossed an interface, for the plaintext checks (also used by tests/multihost).
add_library(etde_test_packet_capture STATIC packet_capture.cc)
target_include_directories(etde_test_packet_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(etde_test_packet_capture PRIVATE etde_warnings)

add_executable(test_security security_test.cc)
target_link_libraries(test_security PRIVATE etde_dds_test_harness etde_test_packet_capture
                      etde_report_json GTest::gtest GTest::gtest_main etde_warnings)
add_dependencies(test_security etde-security-probe etde-camera etde-pose etde-elbow etde-tee
                 etde-monitor etde-sim etde-offline)
gtest_discover_tests(test_security DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS security RUN_SERIAL TRUE TIMEOUT 180)
