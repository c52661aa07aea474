# etde-inspect: summary of a recording. The summary logic is a library so tests can call it.
add_library(etde_inspect src/summary.cc)
target_include_directories(etde_inspect PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_inspect PUBLIC etde_io etde_core nlohmann_json::nlohmann_json
                      PRIVATE etde_warnings)

add_executable(etde-inspect src/main.cc)
target_link_libraries(etde-inspect PRIVATE etde_inspect etde_io CLI11::CLI11 etde_warnings)
install(TARGETS etde-inspect RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Timing of the summary on a synthetic 200-frame 640x480 recording (not a test: timings vary).
add_executable(etde-inspect-bench src/bench_main.cc)
target_link_libraries(etde-inspect-bench PRIVATE etde_inspect etde_io CLI11::CLI11 etde_warnings)
