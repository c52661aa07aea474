# Other vendors' DDS against the etde IDL and components (issue 18): the IDL through a second
# IDL compiler, and an eProsima Fast DDS client (etde-fastdds) talking to the components.
# Fast DDS is used here only: no component links it.
find_program(IDLC idlc REQUIRED)  # Cyclone's, as idl/ uses
find_program(FASTDDSGEN fastddsgen)
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
if(NOT FASTDDSGEN OR NOT fastrtps_FOUND OR NOT fastcdr_FOUND)
  message(FATAL_ERROR "tests/interop needs eProsima Fast DDS and fastddsgen (Debian: fastddsgen "
                      "libfastrtps-dev libfastcdr-dev default-jre-headless); tools/etde setup "
                      "installs them, or configure with -DETDE_BUILD_TESTS=OFF")
endif()
set(IDL ${PROJECT_SOURCE_DIR}/idl/etde_msgs.idl)

# The IDL as written passes both compilers with no warning: Cyclone's idlc with no
# extensibility flag (it warns about a type without explicit extensibility), and fastddsgen
# (which rejects IDL 4 keywords as identifiers).
add_test(NAME idl_idlc_accepts_as_written
         COMMAND ${CMAKE_COMMAND} -DCOMPILER=${IDLC} -DIDL=${IDL}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/idlc_check -DSILENT=ON
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_idl_compiler.cmake)
add_test(NAME idl_fastddsgen_accepts_as_written
         COMMAND ${CMAKE_COMMAND} -DCOMPILER=${FASTDDSGEN} -DIDL=${IDL}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_check "-DARGS=-d;."
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_idl_compiler.cmake)
set_tests_properties(idl_idlc_accepts_as_written idl_fastddsgen_accepts_as_written
                     PROPERTIES LABELS idl)

# Fast DDS's C++ types, generated from the same IDL into the build tree.
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen/fastdds_types)
set(GEN_FILES ${GEN}/etde_msgs.cxx ${GEN}/etde_msgs.h ${GEN}/etde_msgsPubSubTypes.cxx
              ${GEN}/etde_msgsPubSubTypes.h)
add_custom_command(OUTPUT ${GEN_FILES}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}
                   COMMAND ${FASTDDSGEN} -replace -d ${GEN} ${IDL}
                   DEPENDS ${IDL}
                   COMMENT "fastddsgen: Fast DDS types from etde_msgs.idl")
add_library(etde_fastdds_types STATIC ${GEN}/etde_msgs.cxx ${GEN}/etde_msgsPubSubTypes.cxx)
# Generated code: its warnings are fastddsgen's, not ours (no etde_warnings).
target_include_directories(etde_fastdds_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(etde_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(etde-fastdds fastdds_main.cc fastdds_wire.cc)
target_link_libraries(etde-fastdds PRIVATE etde_fastdds_types etde_dds etde_report_json
                      CLI11::CLI11 nlohmann_json::nlohmann_json etde_warnings)

add_executable(test_fastdds_interop interop_test.cc)
target_link_libraries(test_fastdds_interop PRIVATE etde_dds_test_harness etde_report_json
                      GTest::gtest GTest::gtest_main etde_warnings)
target_compile_definitions(test_fastdds_interop PRIVATE
  FASTDDS_PROFILE="${PROJECT_SOURCE_DIR}/deploy/fastdds-loopback.xml")
add_dependencies(test_fastdds_interop etde-fastdds etde-camera etde-pose etde-elbow etde-tee
                 etde-monitor etde-sim etde-offline)
gtest_discover_tests(test_fastdds_interop DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS dds RUN_SERIAL TRUE TIMEOUT 180)
