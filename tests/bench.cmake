# bench.cmake - `isosweep bench` (issue 8): a tiny run whose JSON must parse and hold the keys
# scripts rely on, with finite positive figures; --path/--method filters; --history lines.
isw_add_script_test(bench_smoke bench_smoke.sh LABELS unit bench-smoke)
# tools/sample-run on a tiny job (mpiexec -n 2).
isw_add_script_test(sample_run sample_run.sh LABELS mpi)
set_tests_properties(sample_run PROPERTIES PROCESSORS 2)
