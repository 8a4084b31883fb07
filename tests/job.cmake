# Job files: the `isosweep check` command on the shipped jobs and on a broken one.
isw_add_script_test(check_cli check_cli.sh LABELS script)
isw_add_script_test(run_scaling run_scaling.sh LABELS script)
