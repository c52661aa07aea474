etde_add_test(inspect_test SOURCES inspect_test.cc LIBS etde_inspect etde_io etde_process
              LABELS inspect)
# The end-to-end case runs the built executable.
add_dependencies(inspect_test etde-inspect)
target_compile_definitions(inspect_test PRIVATE ETDE_INSPECT_EXE="$<TARGET_FILE:etde-inspect>")
