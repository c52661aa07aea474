# etde_io: recordings (PCL) and configuration (yaml-cpp).
# PCL is confined to src/cloud_file.cc; the public headers do not include it.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

add_library(etde_io
  src/errors.cc
  src/cli.cc
  src/yaml_param_reader.cc
  src/config.cc
  src/cloud_file.cc
  src/recording.cc
)
target_include_directories(etde_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_io
  PUBLIC etde_core yaml-cpp
  PRIVATE CLI11::CLI11 pcl_io pcl_common etde_warnings)
target_include_directories(etde_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(etde_io PRIVATE
  ETDE_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/etde.yaml" ${PCL_DEFINITIONS})

add_executable(etde-config src/etde_config_main.cc)
target_link_libraries(etde-config PRIVATE etde_io CLI11::CLI11 etde_warnings)
