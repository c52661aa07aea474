# Libraries and executables around the core: recording/config I/O, simulator, offline runner,
# evaluation, benchmarks. (The driver script tools/etde needs no build.)
add_subdirectory(io)
