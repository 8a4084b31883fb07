# Rule 2, vocabulary once: no law or measure name outside schema.h/schema.c (tools/check-vocab).
add_test(NAME check_vocab COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-vocab ${PROJECT_SOURCE_DIR})
set_tests_properties(check_vocab PROPERTIES LABELS rules)
