etde_add_test(test_offline_report_json SOURCES report_json_test.cc LIBS etde_report_json
              LABELS offline)

etde_add_test(test_offline_cli SOURCES offline_cli_test.cc
              LIBS etde_report_json etde_io etde_sim etde_core etde_process nlohmann_json::nlohmann_json
              LABELS offline)
# The test runs etde-offline through the shell: on a cross build (its tests under qemu-user,
# which cannot exec a target binary by itself) through the same emulator.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _etde_emulator)
string(STRIP "${_etde_emulator} $<TARGET_FILE:etde-offline>" _etde_offline_command)
target_compile_definitions(test_offline_cli PRIVATE ETDE_OFFLINE_EXE="${_etde_offline_command}")
add_dependencies(test_offline_cli etde-offline)
