# bench.cmake - `isosweep bench`: a tiny run whose JSON must parse and hold the keys
# scripts rely on, with finite positive figures; --path/--method filters; --history lines.
isw_add_script_test(bench_smoke bench_smoke.sh LABELS unit bench-smoke)
# tools/sample-run on a tiny job (mpiexec -n 2).
isw_add_script_test(sample_run sample_run.sh LABELS mpi)
set_tests_properties(sample_run PROPERTIES PROCESSORS 2)
# isw_bench_kstep (bench/kstep.c), a few steps: it runs, every lane stays on the common path
# (else it fails), and it prints its JSON figures.
add_test(NAME bench_kstep COMMAND isw_bench_kstep --steps 40 --repeats 1 --json)
set_tests_properties(bench_kstep PROPERTIES LABELS "unit;bench-smoke"
  PASS_REGULAR_EXPRESSION "\"staged_ns\": [0-9]")
