etde_add_test(io_config_test SOURCES config_test.cc LIBS etde_io CLI11::CLI11 GTest::gmock
              LABELS io)
etde_add_test(io_recording_test SOURCES recording_test.cc LIBS etde_io GTest::gmock LABELS io)

# The PCL-free PCD codec against PCL's reader and writer (x86: needs PCL).
if(ETDE_WITH_PCL)
  find_package(PCL 1.13 REQUIRED COMPONENTS common io)
  etde_add_test(io_pcd_codec_test SOURCES pcd_codec_test.cc LIBS etde_io pcl_io pcl_common
                LABELS io)
  target_include_directories(io_pcd_codec_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(io_pcd_codec_test PRIVATE ${PCL_DEFINITIONS})
endif()
