# Documentation checks (docs/README.md, "Checks"): no reference outside the repository, every
# header abbreviation in the glossary, and etde-offline's JSON Lines against the schema and the
# conventions document. Debian's python3 (not whatever python3 comes first on PATH), because the
# schema check needs Debian's python3-jsonschema.
find_program(ETDE_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ETDE_DEBIAN_PYTHON3)
  message(WARNING "/usr/bin/python3 not found (tools/etde setup installs it); the docs tests "
                  "will fail until it is there")
  set(ETDE_DEBIAN_PYTHON3 /usr/bin/python3)
endif()

set(docs_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME docs_references
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_references.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_references_selftest
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_references.py --self-test)
add_test(NAME docs_glossary
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_glossary.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_glossary_selftest
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_glossary.py --self-test)
add_test(NAME docs_offline_schema
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_offline_schema.py
                 --sim $<TARGET_FILE:etde-sim> --offline $<TARGET_FILE:etde-offline>
                 --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_references docs_references_selftest docs_glossary
                     docs_glossary_selftest docs_offline_schema PROPERTIES LABELS docs)
add_test(NAME docs_qos_table
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_qos_table.py
                 --pose $<TARGET_FILE:etde-pose> --config ${PROJECT_SOURCE_DIR}/config/etde.yaml
                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs_qos_table_selftest
         COMMAND ${ETDE_DEBIAN_PYTHON3} ${docs_dir}/check_qos_table.py --self-test)
set_tests_properties(docs_qos_table docs_qos_table_selftest PROPERTIES LABELS docs)
