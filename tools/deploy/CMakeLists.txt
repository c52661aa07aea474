# etde_deploy: the deployment description (hosts, networks, what runs where) and the Cyclone
# profiles made from it. etde-deploy: writes every host's profiles.
add_library(etde_deploy src/hosts.cc)
target_include_directories(etde_deploy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etde_deploy PUBLIC etde_io PRIVATE yaml-cpp etde_warnings)

add_executable(etde-deploy src/etde_deploy_main.cc)
target_link_libraries(etde-deploy PRIVATE etde_deploy etde_io CLI11::CLI11 etde_warnings)
install(TARGETS etde-deploy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
