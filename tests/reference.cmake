# reference.cmake - the independent reference integrator (reference.h) beyond its unit test:
# the default method against it (slow) on the real FEMA records (skipped when they are absent)
# and on the built-in synthetic records (everywhere), and `isosweep accuracy --reference
# independent` end to end on a tiny synthetic sample.
isw_add_test(reference_fema LABELS slow ARGS fema)
add_test(NAME reference_builtin COMMAND test_reference_fema builtin)
set_tests_properties(reference_builtin PROPERTIES LABELS slow ENVIRONMENT "${ISW_TEST_ENV}"
  SKIP_RETURN_CODE 77)
isw_add_script_test(accuracy_reference accuracy_reference.sh LABELS script)
