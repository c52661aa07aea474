# The installed tree (issue 15): the Debian package built, installed into a fresh root and run
# from there with the source and build trees hidden; a downstream project on etde::core.
add_test(NAME install_tree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_tree_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CPACK_COMMAND} ${CMAKE_COMMAND})
set_tests_properties(install_tree PROPERTIES LABELS install TIMEOUT 900)
