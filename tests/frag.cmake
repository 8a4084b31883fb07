# frag.cmake - fragility fits, optimisation and the report: script tests on synthetic
# cubes written by frag_mkcube through the engine's cube writer.
add_executable(isw_frag_mkcube ${PROJECT_SOURCE_DIR}/tests/frag_mkcube.c)
target_link_libraries(isw_frag_mkcube PRIVATE isw_par isw_flags)
set(ISW_FRAG_ENV "ISW_FRAG_MKCUBE=$<TARGET_FILE:isw_frag_mkcube>")
foreach(t frag_cli frag_outputs frag_ci_cli)
  isw_add_script_test(${t} ${t}.sh LABELS script)
  set_tests_properties(${t} PROPERTIES ENVIRONMENT "${ISW_TEST_ENV};${ISW_FRAG_ENV}")
endforeach()
