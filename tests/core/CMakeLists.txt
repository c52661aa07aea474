etde_add_test(test_core_params SOURCES params_test.cc LIBS etde_core LABELS core)
