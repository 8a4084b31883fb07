# Progress lines of the long commands (records synth, check) on and off a terminal.
isw_add_script_test(progress progress.sh LABELS script)
