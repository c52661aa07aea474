# etde_core: the RT-ETDE algorithm. Eigen + Ceres only: no DDS, no files, no globals.
add_library(etde_core
  src/params.cc
  src/pipe_geometry.cc
)
target_include_directories(etde_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_core PUBLIC Eigen3::Eigen Ceres::ceres PRIVATE etde_warnings)
