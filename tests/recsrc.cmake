# The record-source resolver end to end: units, folder rules, the cube's source strings.
isw_add_script_test(recsrc_cli recsrc_cli.sh LABELS script)
