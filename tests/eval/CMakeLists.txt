etde_add_test(test_eval_metrics SOURCES metrics_test.cc LIBS etde_eval LABELS eval)
etde_add_test(test_eval_suite SOURCES suite_test.cc LIBS etde_eval LABELS eval)

etde_add_test(test_eval_smoke SOURCES eval_smoke_test.cc
              LIBS etde_eval_runner etde_sim etde_io etde_process nlohmann_json::nlohmann_json
              LABELS eval)
target_compile_definitions(test_eval_smoke PRIVATE ETDE_EVAL_EXE="$<TARGET_FILE:etde-eval>")
add_dependencies(test_eval_smoke etde-eval)
