# etde-dds-bench: DDS latency/loss/CPU of the component pipeline and the frame hop vs ddsperf.
add_executable(etde-dds-bench dds_bench_main.cc)
target_link_libraries(etde-dds-bench PRIVATE etde_dds CLI11::CLI11 etde_warnings)
target_compile_definitions(etde-dds-bench PRIVATE
  ETDE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" ETDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(etde-dds-bench etde-camera etde-pose etde-elbow etde-tee)
