# rules.cmake - the architecture rules a script can check (tools/check-rules: layers, sizes
# and thin commands against tools/rules-allow.txt, history in comments, clang-format).
add_test(NAME check_rules COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-rules)
set_tests_properties(check_rules PROPERTIES LABELS rules)
