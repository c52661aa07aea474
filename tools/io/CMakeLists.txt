# etde_io: recordings and configuration (yaml-cpp). PCD is read and written without PCL
# (src/pcd_codec.cc, liblzf), on every architecture; PLY goes through PCL, confined to
# src/ply_pcl.cc and built where PCL is (not in the on-board build, ETDE_ONBOARD_ONLY).
find_package(liblzf REQUIRED)

add_library(etde_io
  src/errors.cc
  src/cli.cc
  src/yaml_param_reader.cc
  src/config.cc
  src/data_dir.cc
  src/cloud_file.cc
  src/pcd_codec.cc
  src/recording.cc
  src/crash_safe_output.cc
)
target_include_directories(etde_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_io
  PUBLIC etde_core yaml-cpp
  PRIVATE CLI11::CLI11 liblzf::liblzf etde_warnings)
target_compile_definitions(etde_io PRIVATE ETDE_BIN_TO_PREFIX="${ETDE_BIN_TO_PREFIX}")
if(ETDE_WITH_PCL)
  find_package(PCL 1.13 REQUIRED COMPONENTS common io)
  target_sources(etde_io PRIVATE src/ply_pcl.cc)
  target_include_directories(etde_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(etde_io PRIVATE ${PCL_DEFINITIONS})
  target_compile_definitions(etde_io PUBLIC ETDE_IO_HAVE_PLY)
  target_link_libraries(etde_io PRIVATE pcl_io pcl_common)
endif()

add_executable(etde-config src/etde_config_main.cc)
target_link_libraries(etde-config PRIVATE etde_io CLI11::CLI11 etde_warnings)
install(TARGETS etde-config RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
