# Job files: the `isosweep check` command on the shipped jobs and on a broken one.
isw_add_script_test(check_cli check_cli.sh LABELS script)
