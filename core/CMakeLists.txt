# etde_core: the RT-ETDE algorithm. Eigen + Ceres only: no DDS, no files, no globals.
add_library(etde_core
  src/params.cc
  src/pipe_geometry.cc
  src/band_sampling.cc
  src/branch_fit.cc
  src/elliptic_cylinder.cc
  src/initial_cylinder.cc
  src/cylinder_fitter.cc
  src/tof_multipath.cc
  src/multipath_bias.cc
  src/pose_estimator.cc
  src/pose_range_policy.cc
  src/feature_aware_pose.cc
  src/bend_navigator.cc
  src/scs_transform.cc
  src/annulus_detector.cc
  src/circle_fit.cc
  src/circumcircle.cc
  src/elbow_direction.cc
  src/elbow_tangent.cc
  src/elbow_length.cc
  src/elbow_estimator.cc
  src/tee_bands.cc
  src/tee_estimator.cc
  src/partition.cc
  src/feature_tracker.cc
  src/preview_sampler.cc
  src/pipeline.cc
)
target_include_directories(etde_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(etde_core PUBLIC Eigen3::Eigen Ceres::ceres
                      PRIVATE $<BUILD_INTERFACE:etde_warnings>)

# The installed CMake package: find_package(etde) gives etde::core (the same name in this
# build, so a downstream project may also add_subdirectory the repository).
add_library(etde::core ALIAS etde_core)
set_target_properties(etde_core PROPERTIES EXPORT_NAME core)
set(ETDE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/etde)
install(TARGETS etde_core EXPORT etdeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT etdeTargets NAMESPACE etde:: DESTINATION ${ETDE_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(etdeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/etdeConfig.cmake
                              INSTALL_DESTINATION ${ETDE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/etdeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/etdeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/etdeConfigVersion.cmake DESTINATION ${ETDE_CMAKE_DIR})
