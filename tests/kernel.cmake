# Kernel tests beyond the unit set: accuracy on the real FEMA records (slow).
isw_add_test(convergence LABELS slow)
# The batched fallback with test settings: kernel.c is compiled into the test itself, with the
# kernel's own flags (tests/test_kernel_batch.c says why).
isw_add_test(kernel_batch)
target_include_directories(test_kernel_batch PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
target_compile_options(test_kernel_batch PRIVATE -fopenmp-simd -fno-math-errno
  -fno-trapping-math)
# The Hermite step between events (herm_eval), compiled into the test like kernel_batch: its
# order under step refinement against closed forms and by Richardson's ratio.
isw_add_test(herm)
target_include_directories(test_herm PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
target_compile_options(test_herm PRIVATE -fopenmp-simd -fno-math-errno -fno-trapping-math)
# Lanes at rest for good leave the SIMD group early (retire_at_rest): exact, and taken.
isw_add_test(kernel_rest)
target_include_directories(test_kernel_rest PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
target_compile_options(test_kernel_rest PRIVATE -fopenmp-simd -fno-math-errno
  -fno-trapping-math)
