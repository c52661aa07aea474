# etde_eval: suite files, scoring against ground truth, tables and SVG plots (no simulator).
add_library(etde_eval
  src/metrics.cc
  src/plots.cc
  src/suite.cc
  src/summary.cc
  src/tracked.cc
)
target_include_directories(etde_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_eval PUBLIC etde_core etde_io nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt etde_warnings)

# etde_eval_runner: suite cases through the simulator and the pipeline, in memory.
add_library(etde_eval_runner src/runner.cc)
target_link_libraries(etde_eval_runner PUBLIC etde_eval etde_sim etde_core etde_io
                      PRIVATE etde_warnings)

# etde-eval: the evaluation table (and --json, --plot-dir).
add_executable(etde-eval src/eval_main.cc)
target_link_libraries(etde-eval PRIVATE etde_eval_runner CLI11::CLI11 etde_warnings)
install(TARGETS etde-eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# etde-pose-eval: the §4.1 pose-fit table (along-ray vs canonical residual vs PCL RANSAC).
add_executable(etde-pose-eval pose_eval.cc)
target_link_libraries(etde-pose-eval PRIVATE etde_core etde_sim etde_io
                      etde_pcl_cylinder_baseline CLI11::CLI11 etde_warnings)
if(ETDE_BUILD_TESTS)  # --source closed-form: the tests' ray cast (tests/support)
  target_link_libraries(etde-pose-eval PRIVATE etde_test_pipe_raycast)
  target_compile_definitions(etde-pose-eval PRIVATE ETDE_HAVE_CLOSED_FORM)
endif()
