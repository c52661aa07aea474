# Runs one IDL compiler on the project's IDL and fails on a non-zero exit, on any error or
# warning it prints, or with -DSILENT=ON on any output at all (idlc says nothing when all is
# well, and its warning about a type without explicit extensibility contains no "warning").
# The IDL must be accepted as written, with no flag to hide a problem.
#   cmake -DCOMPILER=... -DIDL=... -DOUT=... [-DARGS=a;b] [-DSILENT=ON] -P check_idl_compiler.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND ${COMPILER} ${ARGS} "${IDL}"
                WORKING_DIRECTORY "${OUT}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
message("${COMPILER} ${ARGS} ${IDL} (exit ${rc}):\n${all}")
string(TOLOWER "${all}" lower)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${COMPILER} refused ${IDL} (exit ${rc})")
endif()
if(lower MATCHES "error|warning|exception")
  message(FATAL_ERROR "${COMPILER} printed an error or a warning for ${IDL}")
endif()
string(STRIP "${all}" stripped)
if(SILENT AND NOT stripped STREQUAL "")
  message(FATAL_ERROR "${COMPILER} printed something for ${IDL}; it must accept it silently")
endif()
file(GLOB generated "${OUT}/*")
if(NOT generated)
  message(FATAL_ERROR "${COMPILER} generated nothing for ${IDL}")
endif()
