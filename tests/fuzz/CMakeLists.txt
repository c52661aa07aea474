# Fuzz targets (README.md): with ETDE_FUZZ (clang; tools/etde fuzz) each is a libFuzzer
# executable fuzz_<name>; in the normal build each is a replay test, fuzz_replay_<name>, that
# runs the same entry point on the seed corpus and on every regression input (label fuzz).
set(_fuzz_targets pcd frames_csv config scenario set dds_sample pipeline)
if(ETDE_WITH_PCL)
  list(APPEND _fuzz_targets ply)
endif()
set(_fuzz_libs_pcd etde_io)
set(_fuzz_libs_ply etde_io)
set(_fuzz_libs_frames_csv etde_io)
set(_fuzz_libs_config etde_io)
set(_fuzz_libs_scenario etde_sim etde_io)
set(_fuzz_libs_set etde_sim etde_io)
set(_fuzz_libs_dds_sample etde_dds etde_report_json)
set(_fuzz_libs_pipeline etde_core)

if(ETDE_FUZZ)
  # The parsers under fuzz also get libstdc++'s checks (operator[] in bounds, no empty
  # optional's value), which no sanitizer sees.
  target_compile_definitions(etde_io PRIVATE _GLIBCXX_ASSERTIONS)
endif()

set(ETDE_FUZZ_TARGETS "")
foreach(name IN LISTS _fuzz_targets)
  if(ETDE_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} ${name}_fuzz.cc)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${name})
    add_executable(${exe} ${name}_fuzz.cc replay_main.cc)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME ${exe} COMMAND ${exe} ${inputs})
    set_tests_properties(${exe} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  target_link_libraries(${exe} PRIVATE ${_fuzz_libs_${name}} etde_warnings)
  target_compile_definitions(${exe} PRIVATE ETDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND ETDE_FUZZ_TARGETS ${exe})
endforeach()

if(ETDE_FUZZ)
  # The dds_sample seeds' maker (make_dds_seeds.cc says how to run it).
  add_executable(fuzz_make_dds_seeds make_dds_seeds.cc)
  target_link_libraries(fuzz_make_dds_seeds PRIVATE etde_dds etde_warnings)
endif()
