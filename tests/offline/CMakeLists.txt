etde_add_test(test_offline_report_json SOURCES report_json_test.cc LIBS etde_report_json
              LABELS offline)

etde_add_test(test_offline_cli SOURCES offline_cli_test.cc
              LIBS etde_report_json etde_io etde_sim etde_core nlohmann_json::nlohmann_json
              LABELS offline)
target_compile_definitions(test_offline_cli PRIVATE ETDE_OFFLINE_EXE="$<TARGET_FILE:etde-offline>")
add_dependencies(test_offline_cli etde-offline)
