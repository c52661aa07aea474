# etde_sim: the ToF pipeline simulator (library and the etde-sim tool).
add_library(etde_sim
  src/scenario.cc
  src/pipeline_geometry.cc
  src/simulator.cc
  src/ground_truth_json.cc
)
target_include_directories(etde_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_sim PUBLIC etde_core etde_io PRIVATE nlohmann_json::nlohmann_json
                      yaml-cpp etde_warnings)

# etde-sim makes recordings on the surface side: x86 only (not in ETDE_ONBOARD_ONLY).
if(NOT ETDE_ONBOARD_ONLY)
  find_package(PNG REQUIRED)
  add_executable(etde-sim src/etde_sim_main.cc src/preview.cc)
  target_link_libraries(etde-sim PRIVATE etde_sim etde_io CLI11::CLI11 PNG::PNG etde_warnings)
  install(TARGETS etde-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
