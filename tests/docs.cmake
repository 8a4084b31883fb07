# The documentation rules (tools/check-docs): no ../shared, MODEL.md, STYLE.md or project history
# in the user documentation, every relative link resolves, README <= 1,600 words.
add_test(NAME docs_check COMMAND ${PROJECT_SOURCE_DIR}/tools/check-docs ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_check PROPERTIES LABELS rules)
