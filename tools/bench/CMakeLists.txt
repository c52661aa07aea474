# Benchmarks (Google Benchmark) and the baselines they compare against.

# The on-board build (ETDE_ONBOARD_ONLY, the ARM targets) has bench_pipeline and
# bench_sim_render only: no PCL there, and etde-dds-bench drives the x86 component set.

# PCL's RANSAC cylinder, the §4.1 baseline (benchmark and evaluation only; never in etde_core).
if(ETDE_WITH_PCL)
  find_package(PCL 1.13 REQUIRED COMPONENTS common search features sample_consensus segmentation)
  add_library(etde_pcl_cylinder_baseline src/pcl_cylinder_baseline.cc)
  target_include_directories(etde_pcl_cylinder_baseline PUBLIC
                             ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(etde_pcl_cylinder_baseline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(etde_pcl_cylinder_baseline PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(etde_pcl_cylinder_baseline PUBLIC etde_core
    PRIVATE pcl_common pcl_search pcl_features pcl_sample_consensus pcl_segmentation
            etde_warnings)
endif()

if(ETDE_BUILD_TESTS AND ETDE_WITH_PCL)
  # bench_pose: sampling + fit + transform of a 640×480 frame (§4.1, §5) vs the PCL baseline.
  add_executable(bench_pose bench_pose.cc)
  target_link_libraries(bench_pose PRIVATE etde_core etde_sim etde_pcl_cylinder_baseline
                        benchmark::benchmark etde_warnings)

endif()

if(ETDE_BUILD_TESTS)
  # bench_pipeline: pose + partition + EDE + TDE per 640×480 frame at N_p = 8 and 1; frames from
  # the closed-form scenes of tests/support (etde_test_feature_clouds).
  add_executable(bench_pipeline bench_pipeline.cc)
  target_link_libraries(bench_pipeline PRIVATE etde_core etde_io etde_test_feature_clouds
                        benchmark::benchmark etde_warnings)

  # bench_mcap: what an MCAP recording costs per frame (etde_foxglove) against the report's
  # JSON line, on the pipeline's own reports of simulated frames.
  add_executable(bench_mcap bench_mcap.cc)
  target_link_libraries(bench_mcap PRIVATE etde_foxglove etde_report_json etde_core etde_io
                        etde_sim benchmark::benchmark etde_warnings)
  target_compile_definitions(bench_mcap PRIVATE ETDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # bench_sim_render: one 640×480 frame of the simulator (issue: ≤ 50 ms median on one core).
  add_executable(bench_sim_render bench_sim_render.cc)
  target_link_libraries(bench_sim_render PRIVATE etde_sim benchmark::benchmark etde_warnings)
  target_compile_definitions(bench_sim_render PRIVATE ETDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# etde-dds-bench: DDS latency/loss/CPU of the component pipeline and the frame hop vs ddsperf.
if(NOT ETDE_ONBOARD_ONLY)
  add_executable(etde-dds-bench dds_bench.cc src/proc_stats.cc src/soak.cc src/wakeup_probe.cc)
  target_include_directories(etde-dds-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(etde-dds-bench PRIVATE etde_dds etde_process CLI11::CLI11 etde_warnings)
  target_compile_definitions(etde-dds-bench PRIVATE
    ETDE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" ETDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(etde-dds-bench etde-camera etde-pose etde-elbow etde-tee etde-tether
                   etde-monitor etde-deploy)
endif()

# The qemu-user instruction counter of tools/bench/count-instructions: a host plugin, so only in
# the host (x86) build; it counts the guest instructions of every architecture's bench_pipeline.
if(NOT CMAKE_CROSSCOMPILING)
  add_library(qemu_insn_count MODULE qemu_insn_count.c)
  set_target_properties(qemu_insn_count PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  target_link_libraries(qemu_insn_count PRIVATE etde_warnings)
endif()
