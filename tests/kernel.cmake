# Kernel tests beyond the unit set: accuracy against a 16x finer step (slow) on the built-in
# synthetic records (everywhere) and on the real FEMA records (skipped when they are absent).
isw_add_test(convergence LABELS slow ARGS builtin)
add_test(NAME convergence_fema COMMAND test_convergence fema)
set_tests_properties(convergence_fema PROPERTIES LABELS slow ENVIRONMENT "${ISW_TEST_ENV}"
  SKIP_RETURN_CODE 77)
# The batched fallback with test settings: kernel.c is compiled into the test itself, with the
# kernel's own flags (tests/test_kernel_batch.c says why).
isw_add_test(kernel_batch)
isw_kernel_inside(test_kernel_batch)
# event32's peak-only lanes (peak_lanes_f): the float batch's bits, compiled in like kernel_batch.
isw_add_test(kernel_peak32)
isw_kernel_inside(test_kernel_peak32)
# The Hermite step between events (herm_eval), compiled into the test like kernel_batch: its
# order under step refinement against closed forms and by Richardson's ratio.
isw_add_test(herm)
isw_kernel_inside(test_herm)
# Lanes at rest for good leave the SIMD group early (retire_at_rest): exact, and taken.
isw_add_test(kernel_rest)
isw_kernel_inside(test_kernel_rest)
# A measure added to schema.h does not compile in the kernel or the reference until they
# compute it (their KERNEL_MEASURES / _Static_assert checks).
isw_add_script_test(kernel_new_measure kernel_new_measure.sh LABELS unit ARGS ${CMAKE_C_COMPILER})
