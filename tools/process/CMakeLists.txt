# etde_process: child processes for the multi-process tests and the DDS benchmark (one
# spawner, one way to run a command and read its output). POSIX only, no etde dependencies.
add_library(etde_process src/child_process.cc src/run_command.cc)
target_include_directories(etde_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_process PRIVATE etde_warnings)
