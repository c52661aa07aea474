etde_add_test(test_core_params SOURCES params_test.cc LIBS etde_core LABELS core)
etde_add_test(test_core_pose
  SOURCES pose_sampling_test.cc pose_fit_test.cc pose_scs_transform_test.cc
  LIBS etde_core etde_test_pipe_raycast LABELS core)
etde_add_test(test_core_pose_alloc SOURCES pose_alloc_test.cc
  LIBS etde_core etde_test_pipe_raycast etde_test_alloc_counter LABELS core)
etde_add_test(test_core_elbow SOURCES elbow_test.cc
  LIBS etde_core etde_test_feature_clouds LABELS core)
etde_add_test(test_core_band_index SOURCES band_index_test.cc LIBS etde_core LABELS core)
etde_add_test(test_core_circle_fit SOURCES circle_fit_test.cc LIBS etde_core LABELS core)
etde_add_test(test_core_tee SOURCES tee_test.cc
  LIBS etde_core etde_test_feature_clouds LABELS core)
etde_add_test(test_core_detector SOURCES detector_test.cc
  LIBS etde_core etde_test_feature_clouds etde_test_pipe_raycast LABELS core)
etde_add_test(test_core_partition SOURCES partition_test.cc
  LIBS etde_core etde_test_feature_clouds LABELS core)
etde_add_test(test_core_pipeline SOURCES pipeline_test.cc
  LIBS etde_core etde_test_feature_clouds etde_test_alloc_counter LABELS core)
etde_add_test(test_core_feature_tracker SOURCES feature_tracker_test.cc
  LIBS etde_core etde_test_alloc_counter LABELS core)
etde_add_test(test_core_pose_range_policy SOURCES pose_range_policy_test.cc
  LIBS etde_core etde_test_alloc_counter LABELS core)
etde_add_test(test_core_preview_sampler SOURCES preview_sampler_test.cc
  LIBS etde_core etde_test_pipe_raycast etde_test_alloc_counter LABELS core)
etde_add_test(test_core_bend_navigator SOURCES bend_navigator_test.cc
  LIBS etde_core etde_test_feature_clouds etde_test_alloc_counter LABELS core)
etde_add_test(test_core_multipath_bias SOURCES multipath_bias_test.cc
  LIBS etde_core etde_test_pipe_raycast LABELS core)
