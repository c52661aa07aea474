# etde_core: the RT-ETDE algorithm. Eigen + Ceres only: no DDS, no files, no globals.
add_library(etde_core
  src/params.cc
  src/pipe_geometry.cc
  src/band_sampling.cc
  src/elliptic_cylinder.cc
  src/initial_cylinder.cc
  src/cylinder_fitter.cc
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
target_include_directories(etde_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_core PUBLIC Eigen3::Eigen Ceres::ceres PRIVATE etde_warnings)
