# CPACK_PROJECT_CONFIG_FILE of a cross build's Debian package (deploy/CMakeLists.txt): its
# Depends, since dpkg-shlibdeps cannot resolve libraries in a sysroot. Each shared library the
# target executables load (readelf's NEEDED) is found in the sysroot, and the Debian package
# shipping that soname is looked up in the build host's dpkg database: host and sysroot are the
# same Debian release and every library package of the sysroot is also installed on the host
# (tools/etde PACKAGES), and a library package has the same name on every architecture.
if(NOT CPACK_GENERATOR STREQUAL "DEB" OR NOT CPACK_ETDE_CROSS_TRIPLET)
  return()
endif()
file(GLOB _exes "${CPACK_ETDE_BIN_DIR}/etde-*")
set(_sonames)
foreach(_exe IN LISTS _exes)
  execute_process(COMMAND readelf -d ${_exe} OUTPUT_VARIABLE _dyn COMMAND_ERROR_IS_FATAL ANY)
  string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*\\[[^]]+\\]" _lines "${_dyn}")
  foreach(_line IN LISTS _lines)
    string(REGEX REPLACE ".*\\[([^]]+)\\]" "\\1" _so "${_line}")
    list(APPEND _sonames ${_so})
  endforeach()
endforeach()
list(REMOVE_DUPLICATES _sonames)
execute_process(COMMAND dpkg-architecture -qDEB_HOST_MULTIARCH OUTPUT_VARIABLE _host_triplet
                OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(_packages)
foreach(_so IN LISTS _sonames)
  set(_found "")
  foreach(_dir usr/lib lib)
    if(EXISTS "${CPACK_ETDE_SYSROOT}/${_dir}/${CPACK_ETDE_CROSS_TRIPLET}/${_so}")
      set(_found "/${_dir}/${_host_triplet}/${_so}")
    endif()
  endforeach()
  if(NOT _found)
    message(FATAL_ERROR "${_so}, needed by the ${CPACK_DEBIAN_PACKAGE_ARCHITECTURE} executables, "
                        "is not in the sysroot ${CPACK_ETDE_SYSROOT}")
  endif()
  execute_process(COMMAND dpkg -S ${_found} OUTPUT_VARIABLE _owner RESULT_VARIABLE _rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _rc EQUAL 0)  # usrmerge: the host's file may be listed under the other of /lib, /usr/lib
    string(REGEX REPLACE "^/usr/lib/" "/lib/" _other "${_found}")
    if(_other STREQUAL _found)
      string(REGEX REPLACE "^/lib/" "/usr/lib/" _other "${_found}")
    endif()
    execute_process(COMMAND dpkg -S ${_other} OUTPUT_VARIABLE _owner RESULT_VARIABLE _rc
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "no host package ships ${_found} (${_so}): install its library package "
                        "on the build host (tools/etde setup) to name the target's dependency")
  endif()
  string(REGEX REPLACE ":.*" "" _owner "${_owner}")
  list(APPEND _packages ${_owner})
endforeach()
list(REMOVE_DUPLICATES _packages)
list(SORT _packages)
list(JOIN _packages ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
message(STATUS "etde: ${CPACK_DEBIAN_PACKAGE_ARCHITECTURE} Depends: ${CPACK_DEBIAN_PACKAGE_DEPENDS}")
