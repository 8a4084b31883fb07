# accuracy.cmake - `isosweep accuracy` end to end on a tiny sample of the built-in suite
# (the integrators' accuracy/cost table); the module itself is the unit test test_accuracy.c.
isw_add_script_test(accuracy_cli accuracy_cli.sh LABELS script)
