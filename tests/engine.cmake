# engine.cmake - tests of the sweep engine (issue 4): scheduler under MPI, determinism across
# ranks and threads, the cube file read by h5dump and h5py.

# Until src/core/kernel.c is in the tree, a crude stand-in kernel lets the engine link and run.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/src/core/kernel.c)
  message(STATUS "isosweep: src/core/kernel.c absent: linking tests/fake_kernel.c")
  target_sources(isw_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/fake_kernel.c)
endif()

isw_add_test(sched LABELS mpi NPROCS 2)
