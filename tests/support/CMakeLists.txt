# Test support libraries, shared by every area's tests (and the pose evaluation/benchmark).
# etde_test_alloc_counter: link it into a test to count heap allocations (support/alloc_counter.h).
add_library(etde_test_alloc_counter STATIC alloc_counter.cc)
target_include_directories(etde_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(etde_test_alloc_counter PRIVATE etde_warnings)

# etde_test_pipe_raycast: closed-form ray cast of a straight elliptic pipe (support/pipe_raycast.h).
add_library(etde_test_pipe_raycast STATIC pipe_raycast.cc)
target_include_directories(etde_test_pipe_raycast PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(etde_test_pipe_raycast PUBLIC etde_core PRIVATE etde_warnings)

# etde_test_feature_clouds: closed-form ray-cast elbow and tee scenes (support/feature_clouds.h),
# for the EDE/TDE tests and the pipeline benchmark.
add_library(etde_test_feature_clouds STATIC feature_clouds.cc)
target_include_directories(etde_test_feature_clouds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(etde_test_feature_clouds PUBLIC etde_core PRIVATE etde_warnings)
