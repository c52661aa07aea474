# Thin executables: DDS in, core call, DDS out. etde_dds: what they share (options, QoS table,
# participant, health and its JSON, signals, core <-> wire conversions).
find_package(CycloneDDS REQUIRED)
# RouDi's pool introspection (roudi_pools.h): the iceoryx 2.0 that Debian's libddsc links.
find_package(iceoryx_posh REQUIRED)
add_library(etde_dds
  common/src/qos.cc
  common/src/participant.cc
  common/src/signals.cc
  common/src/options.cc
  common/src/health.cc
  common/src/health_json.cc
  common/src/convert.cc
  common/src/reader_waitset.cc
  common/src/frame_input.cc
  common/src/report_assembler.cc
  common/src/domain_claim.cc
  common/src/loopback_config.cc
  common/src/writer_stats.cc
  common/src/scheduling.cc
  common/src/shared_memory.cc
  common/src/roudi_pools.cc
)
target_include_directories(etde_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(etde_dds PUBLIC etde_idl CycloneDDS::ddsc etde_core etde_io
                      nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11 etde_warnings
                      iceoryx_posh::iceoryx_posh)

# One thin executable per process of the paper's split (§5, Fig. 14) plus ingest and monitor.
function(etde_component name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE etde_dds CLI11::CLI11 etde_warnings ${ARGN})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
etde_component(etde-elbow elbow/elbow_main.cc)
etde_component(etde-tee tee/tee_main.cc)
etde_component(etde-pose pose/pose_main.cc)
etde_component(etde-camera camera/camera_main.cc etde_sim)
etde_component(etde-tether tether/tether_main.cc)
if(NOT ETDE_ONBOARD_ONLY)  # the monitor runs on the surface computer: x86 only
  etde_component(etde-monitor monitor/monitor_main.cc etde_report_json etde_foxglove etde_foxglove_ws
                 nlohmann_json::nlohmann_json)
endif()
