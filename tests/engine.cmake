# engine.cmake - tests of the sweep engine: scheduler under MPI, determinism across
# ranks and threads, the cube file read by h5dump and h5py.

isw_add_test(sched LABELS mpi NPROCS 2)

# A whole engine run on a built-in tiny sweep, for the script tests below.
add_executable(isw_engine_drv ${PROJECT_SOURCE_DIR}/tests/engine_drv.c)
target_link_libraries(isw_engine_drv PRIVATE isw_par isw_flags)
set(ISW_ENGINE_ENV "ISW_ENGINE_DRV=$<TARGET_FILE:isw_engine_drv>" "ISW_MPIEXEC=${MPIEXEC_EXECUTABLE}")
isw_add_script_test(determinism engine_determinism.sh LABELS mpi)
set_tests_properties(determinism PROPERTIES ENVIRONMENT "${ISW_TEST_ENV};${ISW_ENGINE_ENV}"
  PROCESSORS 2)

isw_add_script_test(cube_read cube_read.sh LABELS script)
set_tests_properties(cube_read PROPERTIES ENVIRONMENT "${ISW_TEST_ENV};${ISW_ENGINE_ENV}")
isw_add_script_test(cube_full cube_full.sh LABELS script)
set_tests_properties(cube_full PROPERTIES ENVIRONMENT "${ISW_TEST_ENV};${ISW_ENGINE_ENV}")

# The README's main command, and signals (need jobs/demo.job and the synthetic suite).
isw_add_script_test(demo_run demo_run.sh LABELS mpi)
isw_add_script_test(run_signal run_signal.sh LABELS mpi)
set_tests_properties(demo_run run_signal PROPERTIES
  ENVIRONMENT "${ISW_TEST_ENV};${ISW_ENGINE_ENV}" PROCESSORS 2)
