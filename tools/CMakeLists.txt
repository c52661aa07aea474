# Libraries and executables around the core: recording/config I/O, simulator, offline runner,
# evaluation, benchmarks. (The driver script tools/etde needs no build.)
add_subdirectory(io)
add_subdirectory(inspect)
add_subdirectory(sim)
add_subdirectory(offline)
add_subdirectory(eval)
add_subdirectory(bench)
add_subdirectory(deploy)
