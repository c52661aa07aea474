# A project outside etde that uses the installed core: find_package(etde) gives etde::core.
#   cmake -S tests/install/downstream -B B -DCMAKE_PREFIX_PATH=/opt/etde && cmake --build B
cmake_minimum_required(VERSION 3.25)
project(etde_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(etde 0.1 REQUIRED)
add_executable(downstream downstream.cc)
target_link_libraries(downstream PRIVATE etde::core)
