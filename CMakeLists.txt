cmake_minimum_required(VERSION 3.25)
project(etde VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Real-time elbow and T-junction detection and estimation for PIGs")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Installed under one prefix (the Debian package: /opt/etde, where deploy/etde@.service looks):
# bin/, config/, deploy/, lib/, include/. The executables find config/ and deploy/ relative to
# their own location (tools/io/include/etde/io/data_dir.h); the build tree has the same layout:
# build/bin beside build/config and build/deploy, links to the source's.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /opt/etde CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  message(FATAL_ERROR "CMAKE_INSTALL_BINDIR must be relative to the prefix (the executables "
                      "find config/ from it), not ${CMAKE_INSTALL_BINDIR}")
endif()
file(RELATIVE_PATH ETDE_BIN_TO_PREFIX "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
if(NOT CMAKE_BINARY_DIR STREQUAL PROJECT_SOURCE_DIR)
  foreach(_etde_data_dir config deploy)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${_etde_data_dir} ${CMAKE_BINARY_DIR}/${_etde_data_dir}
         SYMBOLIC)
  endforeach()
endif()

option(ETDE_WERROR "Treat warnings as errors" OFF)
option(ETDE_BUILD_TESTS "Build the tests" ON)
# The on-board half only (the ARM targets, deploy/toolchains): core, etde_io without PCL,
# etde-camera, etde-pose, etde-elbow, etde-tee, etde-offline, the pipeline benchmark and their
# tests. The surface and tool executables stay x86-only (deploy/README.md says which and why).
option(ETDE_ONBOARD_ONLY "Build only the on-board executables and their tests" OFF)
if(ETDE_ONBOARD_ONLY)
  set(_etde_pcl_default OFF)
else()
  set(_etde_pcl_default ON)
endif()
option(ETDE_WITH_PCL "PCL for PLY recordings and the RANSAC baseline" ${_etde_pcl_default})
if(ETDE_ONBOARD_ONLY AND ETDE_WITH_PCL)
  message(FATAL_ERROR "ETDE_ONBOARD_ONLY builds without PCL; do not set ETDE_WITH_PCL with it")
endif()
if(NOT ETDE_ONBOARD_ONLY AND NOT ETDE_WITH_PCL)
  message(FATAL_ERROR "the full build needs PCL (the RANSAC baseline); ETDE_WITH_PCL=OFF is "
                      "for ETDE_ONBOARD_ONLY")
endif()

# Sanitizers for every target (tools/etde test --sanitize LIST): address,undefined for the whole
# suite, thread for the DDS and component tests. Any report aborts the test that caused it.
set(ETDE_SANITIZE "" CACHE STRING "Comma-separated -fsanitize list for every target (empty: none)")
if(ETDE_SANITIZE)
  add_compile_options(-fsanitize=${ETDE_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ETDE_SANITIZE})
  # gcc 12 at -O1 with ASan warns maybe-uninitialized inside libstdc++'s <regex> (std::function
  # in _NFA::_M_insert_alt, from tools/deploy/src/hosts.cc): a false positive gcc's manual
  # expects with -fsanitize=address; with -Werror it stopped the suite's build at step 76.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
# libFuzzer targets (tests/fuzz; clang only, its own build directory: tools/etde fuzz). Every
# target is instrumented for coverage; the fuzzers themselves link libFuzzer's main.
option(ETDE_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(ETDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ETDE_FUZZ needs clang (CXX=clang++; tools/etde fuzz sets it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every project target links this for the warning set (-Werror in CI via tools/etde test).
add_library(etde_warnings INTERFACE)
target_compile_options(etde_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${ETDE_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

if(ETDE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(idl)
add_subdirectory(components)
# config/, deploy/, the systemd unit and the Debian package (CPack); built in build/package
add_subdirectory(deploy package)
if(ETDE_BUILD_TESTS)
  add_subdirectory(tests)
elseif(ETDE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
