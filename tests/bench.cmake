# bench.cmake - `isosweep bench` (issue 8): a tiny run whose JSON must parse and hold the keys
# scripts rely on, with finite positive figures; --path/--method filters; --history lines.
isw_add_script_test(bench_smoke bench_smoke.sh LABELS unit bench-smoke)
